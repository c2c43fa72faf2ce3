#include "tools/perception_run.h"

#include <chrono>

#include "sim/ground_truth.h"
#include "sim/world.h"

namespace declutter::tools {

PerceptionRun RunPerception(const sim::Scene& scene, std::uint64_t seed, const sim::KinectConfig& kinect,
                            const perception::SegmentationConfig& config) {
  PerceptionRun run;
  const auto t0 = std::chrono::steady_clock::now();
  sim::SimWorld world(scene);
  world.Forward();
  sim::SyntheticKinect sensor(world.model(), kinect, seed);
  run.frame = sensor.Capture(world.data());
  run.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  run.result = perception::SegmentTabletop(run.frame, config);
  if (!run.frame.labels.empty()) run.evaluation = perception::EvaluateSegmentation(run.frame, run.result);
  run.truth = sim::GroundTruthTabletopScene(scene);
  run.footprints = perception::EvaluateFootprints(run.evaluation, run.result.scene, run.truth);
  return run;
}

}  // namespace declutter::tools
