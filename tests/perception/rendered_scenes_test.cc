// Acceptance tests of the tabletop pipeline on frames of the real synthetic Kinect (MuJoCo + OSMesa
// rendering with the Kinect noise model on): hand-made scenes, counted objects and IoU >= 0.8 each.

#include <catch2/catch.hpp>

#include "common/world_spec.h"
#include "perception/evaluation.h"
#include "perception/tabletop.h"
#include "sim/kinect.h"
#include "sim/world.h"
#include "tests/perception/synthetic_frame.h"

using namespace declutter;
using namespace declutter::perception;
using declutter::testing::Box;
using declutter::testing::Cylinder;

namespace {

DepthFrame RenderFrame(const std::vector<sim::SceneObject>& objects, std::uint64_t seed) {
  sim::Scene scene;
  scene.name = "rendered test";
  scene.world = DefaultWorldSpec();
  scene.objects = objects;
  sim::SimWorld world(scene);
  world.Forward();
  sim::KinectConfig kinect;
  REQUIRE(kinect.noise.enabled);
  sim::SyntheticKinect sensor(world.model(), kinect, seed);
  return sensor.Capture(world.data());
}

void CheckSegmentation(const std::vector<sim::SceneObject>& objects, std::uint64_t seed) {
  const DepthFrame frame = RenderFrame(objects, seed);
  REQUIRE(frame.labels.size() == frame.size());
  const SegmentationResult r = SegmentTabletop(frame, SegmentationConfig{});
  REQUIRE(r.status == PerceptionStatus::kOk);
  const SegmentationEvaluation e = EvaluateSegmentation(frame, r);
  INFO("found " << e.found_objects << ", true " << e.true_objects << ", lccp segments " << r.num_lccp_segments
                << ", fragments merged " << r.num_merged_fragments << ", dropped " << r.dropped.size());
  CHECK(e.true_objects == static_cast<int>(objects.size()));
  CHECK(e.found_objects == static_cast<int>(objects.size()));
  for (const ObjectMatch& o : e.objects) {
    INFO("object " << o.true_id << ": " << o.true_points << " points, IoU " << o.iou << ", segments " << o.segments);
    CHECK(o.iou >= 0.8);
  }
  CHECK(e.under_segmented_segments == 0);
  CHECK(e.unmatched_segments == 0);
  CHECK(r.scene.table.normal_B.z() > 0.999);
}

}  // namespace

TEST_CASE("Rendered: one box", "[perception][rendered]") {
  CheckSegmentation({Box(0, 0.62, 0.05, {0.06, 0.04, 0.08}, 0.4)}, 1);
}

TEST_CASE("Rendered: three separated objects", "[perception][rendered]") {
  CheckSegmentation({Box(0, 0.50, -0.20, {0.05, 0.05, 0.05}), Box(1, 0.75, 0.10, {0.08, 0.04, 0.06}, 0.7),
                     Cylinder(2, 0.55, 0.25, 0.03, 0.10)},
                    2);
}

TEST_CASE("Rendered: two touching boxes of different heights", "[perception][rendered]") {
  CheckSegmentation({Box(0, 0.60, 0.0, {0.06, 0.06, 0.05}), Box(1, 0.66, 0.0, {0.06, 0.06, 0.10})}, 3);
}

TEST_CASE("Rendered: a box on a box", "[perception][rendered]") {
  CheckSegmentation({Box(0, 0.60, 0.0, {0.12, 0.12, 0.05}), Box(1, 0.60, 0.0, {0.05, 0.05, 0.05}, 0.3, 0.05)}, 4);
}

TEST_CASE("Rendered: a cylinder beside a box", "[perception][rendered]") {
  CheckSegmentation({Box(0, 0.62, -0.05, {0.06, 0.06, 0.08}), Cylinder(1, 0.62, 0.03, 0.03, 0.08)}, 5);
}

TEST_CASE("Rendered: a 1.5 cm flat box survives", "[perception][rendered]") {
  CheckSegmentation({Box(0, 0.60, 0.0, {0.08, 0.06, 0.015})}, 6);
}

TEST_CASE("Rendered: the same frame gives the same segmentation", "[perception][rendered]") {
  const DepthFrame frame = RenderFrame({Box(0, 0.50, -0.10, {0.05, 0.05, 0.05}), Box(1, 0.56, -0.10, {0.06, 0.05, 0.09}),
                                        Cylinder(2, 0.70, 0.15, 0.035, 0.12)},
                                       7);
  const SegmentationResult a = SegmentTabletop(frame, SegmentationConfig{});
  const SegmentationResult b = SegmentTabletop(frame, SegmentationConfig{});
  REQUIRE(a.status == PerceptionStatus::kOk);
  CHECK(a.scene.objects.size() == 3);
  CHECK((a.object_pixels == b.object_pixels));
  CHECK(a.scene.table.offset_m == b.scene.table.offset_m);
  // And the same seed renders the same frame, hence the same segmentation.
  const DepthFrame again = RenderFrame({Box(0, 0.50, -0.10, {0.05, 0.05, 0.05}), Box(1, 0.56, -0.10, {0.06, 0.05, 0.09}),
                                        Cylinder(2, 0.70, 0.15, 0.035, 0.12)},
                                       7);
  const bool same_again = SegmentTabletop(again, SegmentationConfig{}).object_pixels == a.object_pixels;
  CHECK(same_again);
}

TEST_CASE("Rendered: a tall box standing on a wide box off the optical axis", "[perception][rendered]") {
  // VCCS supervoxels straddle the corner where the upper box's side meets the lower box's top; the
  // multi-top split separates what LCCP joins there.
  CheckSegmentation({Box(0, 0.41, 0.31, {0.11, 0.092, 0.067}), Box(1, 0.417, 0.308, {0.047, 0.091, 0.148}, 0.0, 0.067)}, 8);
}

TEST_CASE("Rendered: adjacent boxes of different heights off the optical axis", "[perception][rendered]") {
  CheckSegmentation({Box(0, 0.45, -0.30, {0.113, 0.093, 0.067}), Box(1, 0.45, -0.2235, {0.10, 0.06, 0.088}),
                     Box(2, 0.80, 0.30, {0.05, 0.05, 0.12}), Box(3, 0.80, 0.3505, {0.05, 0.05, 0.06})},
                    9);
}

TEST_CASE("Rendered: a short and a tall box side by side with their side faces in one plane", "[perception][rendered]") {
  // Off the optical axis the camera sees the two boxes' common side face (x = 0.421 m), which LCCP
  // returns as one fragment with no top, wider in footprint than either top: it is split between
  // the boxes, the part above the short box's top going to the tall one.
  CheckSegmentation({Box(0, 0.40, -0.10, {0.042, 0.06, 0.094}), Box(1, 0.40, -0.1605, {0.042, 0.06, 0.147})}, 3);
}
