#pragma once
/// @file
/// The synthetic Kinect v1: off-screen rendering of the model camera "kinect" plus the Kinect noise
/// model, producing `perception::DepthFrame`s (the sensor input of the loop). This is what
/// `SimBackend::sense()` calls:
///
///     SyntheticKinect kinect(model, KinectConfig{}, /*seed=*/42);
///     mj_forward(model, data);                       // camera and geom poses up to date
///     perception::DepthFrame frame = kinect.Capture(data);
///
/// One capture renders the camera's depth (with RGB if asked), the label image if asked, and, with
/// projector shadows on, the projector's depth: about 25 ms of software rendering each.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>

#include "common/config_fields.h"
#include "common/json_reader.h"
#include "common/rng.h"
#include "perception/depth_frame.h"
#include "sim/kinect_noise.h"
#include "sim/offscreen_renderer.h"

namespace declutter::sim {

/// The fields of KinectConfig (common/config_fields.h).
#define DECLUTTER_KINECT_CONFIG_FIELDS(FIELD)                                                                          \
  FIELD(perception::CameraIntrinsics, intrinsics, {}, Any(),                                                           \
        "Kinect v1 depth defaults (docs/facts/kinect.md §3.1); fx == fy")                                              \
  FIELD(RendererConfig, renderer, {}, Any(), "camera name and clipping planes")                                        \
  FIELD(KinectNoiseConfig, noise, {}, Any(), "the noise model; noise.enabled = false gives clean depth")               \
  FIELD(bool, rgb, true, Any(), "also fill DepthFrame::rgb (same render pass as depth)")                               \
  FIELD(bool, labels, true, Any(), "also fill DepthFrame::labels (one extra render pass)")

/// Everything that defines the synthetic sensor (`run --kinect-config`, the record's "kinect").
struct KinectConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_KINECT_CONFIG_FIELDS)
  /// intrinsics.fx == intrinsics.fy (the MuJoCo renderer's square pixels).
  static void CheckRelations(const KinectConfig& c, const ConfigPath& where);
};

/// A synthetic Kinect bound to one model. Owns its renderer (one OSMesa context) and its noise
/// generator, seeded once: the k-th capture of two sensors with the same seed and config on the same
/// states is identical bit for bit.
class SyntheticKinect {
 public:
  /// `model` must outlive the sensor and have a camera named `config.renderer.camera_name` and an
  /// off-screen buffer of at least the image size. Throws BadInput for a bad config, Error if OSMesa fails.
  SyntheticKinect(const mjModel* model, const KinectConfig& config, std::uint64_t seed);

  /// Captures one frame of the state in `data` (precondition: mj_forward or mj_kinematics ran):
  /// depth (noisy unless noise is off), intrinsics, X_BC of the camera's optical frame in the world
  /// frame B, timestamp = data->time, optional RGB and labels, and metadata (renderer, GL version,
  /// config, seed, frame index, clean-depth statistics).
  perception::DepthFrame Capture(mjData* data);

  /// The clean rendered depth of the last capture (before noise), for tests and benchmarks.
  const std::vector<float>& last_clean_depth() const { return clean_depth_; }
  /// The projector view of the last capture (empty depth unless shadows are on).
  const ProjectorView& last_projector_view() const { return projector_; }
  const KinectConfig& config() const { return config_; }
  OffscreenRenderer& renderer() { return renderer_; }

 private:
  KinectConfig config_;
  OffscreenRenderer renderer_;
  std::uint64_t seed_;
  Rng rng_;
  std::int64_t frame_index_ = 0;
  std::vector<float> clean_depth_;
  ProjectorView projector_;
};

}  // namespace declutter::sim
