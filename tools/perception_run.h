#pragma once
// Shared by `declutter perceive` and `declutter bench perception`: render a scene's synthetic Kinect
// frame and segment it.

#include <cstdint>
#include <vector>

#include "perception/depth_frame.h"
#include "perception/evaluation.h"
#include "perception/tabletop.h"
#include "sim/kinect.h"
#include "sim/scene.h"

namespace declutter::tools {

/// One scene through the sensor and the pipeline.
struct PerceptionRun {
  perception::DepthFrame frame;            ///< the rendered, noisy frame (with labels)
  perception::SegmentationResult result;   ///< the segmentation
  perception::SegmentationEvaluation evaluation;  ///< against the frame's labels
  perception::TabletopScene truth;         ///< the scene's ground truth (sim::GroundTruthTabletopScene)
  std::vector<perception::FootprintError> footprints;  ///< matched objects' boxes against the truth
  double render_ms = 0;                    ///< time to build the world and render the frame
};

/// Builds the MuJoCo world of `scene` (arm at home), renders one frame with the synthetic Kinect
/// (noise seeded with `seed`), segments it with `config` and evaluates it (segments against the
/// object-id image, matched objects' footprints against the ground-truth boxes).
PerceptionRun RunPerception(const sim::Scene& scene, std::uint64_t seed, const sim::KinectConfig& kinect,
                            const perception::SegmentationConfig& config);

}  // namespace declutter::tools
