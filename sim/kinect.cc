#include "sim/kinect.h"

#include <cmath>

#include "common/error.h"
#include "perception/frame_io.h"

namespace declutter::sim {

void KinectConfig::CheckRelations(const KinectConfig& c, const ConfigPath& where) {
  const perception::CameraIntrinsics& K = c.intrinsics;
  if (std::abs(K.fx - K.fy) > 1e-9 * K.fx)
    where.Field("intrinsics").Fail("fy", "the MuJoCo renderer needs fx == fy > 0 (got fx " + std::to_string(K.fx) + ", fy " +
                                             std::to_string(K.fy) + ")");
}

SyntheticKinect::SyntheticKinect(const mjModel* model, const KinectConfig& config, std::uint64_t seed)
    : config_((ValidateConfig(config, "kinect config"), config)), renderer_(model, config.renderer), seed_(seed), rng_(seed) {}

perception::DepthFrame SyntheticKinect::Capture(mjData* data) {
  DECLUTTER_THROW_UNLESS(data != nullptr, "SyntheticKinect::Capture: null data");
  perception::DepthFrame frame;
  frame.intrinsics = config_.intrinsics;
  frame.X_BC = renderer_.CameraPose(*data);
  frame.timestamp_s = data->time;
  renderer_.RenderDepth(data, frame.X_BC, frame.intrinsics, &clean_depth_, config_.rgb ? &frame.rgb : nullptr);
  if (config_.labels) renderer_.RenderLabels(data, frame.X_BC, frame.intrinsics, &frame.labels);

  const KinectNoiseConfig& noise = config_.noise;
  const bool shadows = noise.enabled && noise.projector_shadows;
  projector_.depth_m.clear();
  if (shadows) {
    projector_.intrinsics = ProjectorIntrinsics(frame.intrinsics);
    renderer_.RenderDepth(data, ProjectorPose(frame.X_BC, noise), projector_.intrinsics, &projector_.depth_m);
  }
  // Each frame draws from its own child stream, so a frame's noise does not depend on how many draws
  // the previous frames needed.
  Rng frame_rng(rng_.NextSeed());
  ApplyKinectNoise(clean_depth_, frame.intrinsics, noise, shadows ? &projector_ : nullptr, &frame_rng, &frame.depth_m);

  std::size_t valid = 0;
  for (float z : frame.depth_m) valid += !std::isnan(z);
  frame.metadata = {{"sensor", "synthetic Kinect v1 (MuJoCo off-screen rendering + noise model)"},
                    {"gl_renderer", renderer_.gl_renderer()},
                    {"gl_version", renderer_.gl_version()},
                    {"camera", config_.renderer.camera_name},
                    {"config", ConfigToJson(config_)},
                    {"seed", seed_},
                    {"frame_index", frame_index_},
                    {"valid_pixels", valid},
                    {"depth_step_at_4m_m", DepthStep(4.0, config_.renderer.znear_m, config_.renderer.zfar_m)}};
  ++frame_index_;
  return frame;
}

}  // namespace declutter::sim
