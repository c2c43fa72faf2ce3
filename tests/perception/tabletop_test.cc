// The tabletop pipeline on analytically ray-cast frames (tests/perception/synthetic_frame.h).

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "common/error.h"
#include "perception/evaluation.h"
#include "perception/tabletop.h"
#include "tests/perception/synthetic_frame.h"

using namespace declutter;
using namespace declutter::perception;
using declutter::testing::Box;
using declutter::testing::Cylinder;
using declutter::testing::RayCastFrame;

namespace {

sim::Scene MakeScene(std::vector<sim::SceneObject> objects) {
  sim::Scene s;
  s.name = "test";
  s.objects = std::move(objects);
  return s;
}

/// Segments the scene's noisy frame and checks the object count and every object's IoU.
SegmentationEvaluation SegmentAndCheck(const sim::Scene& scene, std::uint64_t seed, double min_iou = 0.8) {
  const DepthFrame frame = RayCastFrame(scene, seed);
  const SegmentationResult r = SegmentTabletop(frame, SegmentationConfig{});
  REQUIRE(r.status == PerceptionStatus::kOk);
  const SegmentationEvaluation e = EvaluateSegmentation(frame, r);
  INFO("found " << e.found_objects << " objects, true " << e.true_objects << ", dropped " << r.dropped.size()
                << " segments, lccp " << r.num_lccp_segments);
  CHECK(e.true_objects == static_cast<int>(scene.objects.size()));
  CHECK(e.found_objects == static_cast<int>(scene.objects.size()));
  for (const ObjectMatch& o : e.objects) {
    INFO("object " << o.true_id << ": " << o.true_points << " points, IoU " << o.iou);
    CHECK(o.iou >= min_iou);
  }
  CHECK(e.under_segmented_segments == 0);
  CHECK(e.unmatched_segments == 0);
  return e;
}

}  // namespace

TEST_CASE("The table normal points up whatever RANSAC's sign", "[perception]") {
  const Eigen::Vector3d camera(0.65, 0.0, 1.1);
  // The plane z = 0.02, given with both signs and unnormalised.
  for (double sign : {1.0, -1.0}) {
    const TablePlane p = OrientedTablePlane(sign * Eigen::Vector4d(0, 0, 2, -0.04), camera);
    CHECK(p.normal_B.isApprox(Eigen::Vector3d::UnitZ()));
    CHECK(p.offset_m == Approx(-0.02));
    CHECK(p.Height(Eigen::Vector3d(0.5, 0.1, 0.12)) == Approx(0.10));
  }
  // A camera below a plane makes "up" point down: the normal always faces the viewpoint.
  const TablePlane below = OrientedTablePlane(Eigen::Vector4d(0, 0, 1, 0), Eigen::Vector3d(0, 0, -1));
  CHECK(below.normal_B.isApprox(-Eigen::Vector3d::UnitZ()));
  CHECK_THROWS_AS(OrientedTablePlane(Eigen::Vector4d(0, 0, 0, 1), camera), BadInput);
  CHECK_THROWS_AS(OrientedTablePlane(Eigen::Vector4d(0, 0, 1, -1.1), camera), BadInput);
}

TEST_CASE("The segmented table plane is oriented up and matches the table", "[perception]") {
  // RANSAC's sign is arbitrary; on these frames the table must come out as z = 0 with the normal up.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const DepthFrame f = RayCastFrame(MakeScene({Box(0, 0.6, 0.0, {0.05, 0.05, 0.05})}), seed);
    const SegmentationResult r = SegmentTabletop(f, SegmentationConfig{});
    REQUIRE(r.status == PerceptionStatus::kOk);
    CHECK(r.scene.table.normal_B.z() > 0.999);
    CHECK(std::abs(r.scene.table.offset_m) < 0.003);
    CHECK(r.scene.table.Height(f.X_BC.translation()) > 1.0);
    // The outline is the 0.8 x 1.0 m table top, counter-clockwise seen from above.
    REQUIRE(r.scene.table_hull_B.size() >= 4);
    double area = 0;
    const auto& h = r.scene.table_hull_B;
    for (std::size_t i = 0; i < h.size(); ++i) area += h[i].cross(h[(i + 1) % h.size()]).z();
    CHECK(0.5 * area == Approx(0.8).margin(0.03));
  }
}

TEST_CASE("Segmentation config loads from JSON and names bad fields", "[perception]") {
  const SegmentationConfig c =
      ConfigFromJson<SegmentationConfig>(nlohmann::json{{"concavity_tolerance_rad", 10.0 * M_PI / 180.0}, {"min_points_per_object", 150}}, "c.json");
  CHECK(c.concavity_tolerance_rad == 10.0 * M_PI / 180.0);
  CHECK(c.min_points_per_object == 150);
  CHECK(c.voxel_resolution_m == 0.005);  // default kept
  CHECK(ConfigFromJson<SegmentationConfig>(ConfigToJson(c), "round trip").min_points_per_object == 150);
  CHECK_THROWS_WITH(ConfigFromJson<SegmentationConfig>(nlohmann::json{{"seed_resolution", 0.02}}, "c.json"),
                    Catch::Contains("seed_resolution"));
  CHECK_THROWS_WITH(ConfigFromJson<SegmentationConfig>(nlohmann::json{{"seed_resolution_m", 0.001}}, "c.json"),
                    Catch::Contains("c.json: $.seed_resolution_m"));
  CHECK_THROWS_AS(ConfigFromJson<SegmentationConfig>(nlohmann::json{{"voxel_resolution_m", "a"}}, "c.json"), BadInput);
}

TEST_CASE("Bad frames give a status, not a crash", "[perception]") {
  const SegmentationConfig config;
  SECTION("empty frame") {
    DepthFrame f;
    const SegmentationResult r = SegmentTabletop(f, config);
    CHECK(r.status == PerceptionStatus::kEmptyFrame);
    CHECK_FALSE(r.message.empty());
  }
  SECTION("depth array of the wrong size") {
    DepthFrame f;
    f.depth_m.assign(100, 1.0f);
    CHECK(SegmentTabletop(f, config).status == PerceptionStatus::kInvalidFrame);
  }
  SECTION("all NaN") {
    DepthFrame f;
    f.depth_m.assign(f.size(), std::numeric_limits<float>::quiet_NaN());
    const SegmentationResult r = SegmentTabletop(f, config);
    CHECK(r.status == PerceptionStatus::kNoValidDepth);
    CHECK(r.scene.objects.empty());
  }
  SECTION("no table in view: the camera looks at the floor beside the table from the side") {
    sim::Scene scene = MakeScene({});
    CameraMountSpec wall_view;  // looking horizontally: only a vertical wall of boxes
    wall_view.position_m = {0.65, 0.0, 0.3};
    wall_view.look_at_m = {0.65, 2.0, 0.3};
    wall_view.image_up_m = {0, 0, 1};
    scene.objects.push_back(Box(0, 0.65, 1.0, {3.0, 0.1, 3.0}, 0.0, -1.0));
    const DepthFrame f = RayCastFrame(scene, 7u, wall_view);
    const SegmentationResult r = SegmentTabletop(f, config);
    CHECK(r.status == PerceptionStatus::kNoTable);
    CHECK_FALSE(r.message.empty());
  }
  SECTION("an empty table gives no objects") {
    const DepthFrame f = RayCastFrame(MakeScene({}), 3u);
    const SegmentationResult r = SegmentTabletop(f, config);
    CHECK(r.status == PerceptionStatus::kOk);
    CHECK(r.scene.objects.empty());
  }
}

TEST_CASE("One box", "[perception]") {
  const sim::Scene scene = MakeScene({Box(0, 0.62, 0.05, {0.06, 0.04, 0.08}, 0.4)});
  SegmentAndCheck(scene, 11);
}

TEST_CASE("Three separated objects", "[perception]") {
  const sim::Scene scene = MakeScene({Box(0, 0.50, -0.20, {0.05, 0.05, 0.05}), Box(1, 0.75, 0.10, {0.08, 0.04, 0.06}, 0.7),
                                      Cylinder(2, 0.55, 0.25, 0.03, 0.10)});
  SegmentAndCheck(scene, 12);
}

TEST_CASE("Two touching boxes of different heights", "[perception]") {
  const sim::Scene scene = MakeScene({Box(0, 0.60, 0.0, {0.06, 0.06, 0.05}), Box(1, 0.66, 0.0, {0.06, 0.06, 0.10})});
  SegmentAndCheck(scene, 13);
}

TEST_CASE("A box on a box", "[perception]") {
  const sim::Scene scene =
      MakeScene({Box(0, 0.60, 0.0, {0.12, 0.12, 0.05}), Box(1, 0.60, 0.0, {0.05, 0.05, 0.05}, 0.3, 0.05)});
  SegmentAndCheck(scene, 14);
}

TEST_CASE("A cylinder beside a box", "[perception]") {
  const sim::Scene scene = MakeScene({Box(0, 0.62, -0.05, {0.06, 0.06, 0.08}), Cylinder(1, 0.62, 0.03, 0.03, 0.08)});
  SegmentAndCheck(scene, 15);
}

TEST_CASE("A 1.5 cm flat object survives the low cut", "[perception]") {
  const sim::Scene scene = MakeScene({Box(0, 0.60, 0.0, {0.08, 0.06, 0.015})});
  SegmentAndCheck(scene, 16);
}

TEST_CASE("Object geometry: rich hull outward, box on the table, centroid", "[perception]") {
  const double yaw = 0.5;
  const sim::Scene scene = MakeScene({Box(0, 0.60, 0.05, {0.10, 0.05, 0.07}, yaw)});
  const DepthFrame f = RayCastFrame(scene, 21);
  const SegmentationResult r = SegmentTabletop(f, SegmentationConfig{});
  REQUIRE(r.status == PerceptionStatus::kOk);
  REQUIRE(r.scene.objects.size() == 1);
  const TabletopObject& o = r.scene.objects[0];
  // Box: axis 0 along the long side (either sign), extents close to the true ones, centre above (x, y).
  CHECK(std::abs(o.box.axes_B.col(0).dot(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0))) > 0.99);
  CHECK(o.box.axes_B.col(2).isApprox(r.scene.table.normal_B));
  CHECK(o.box.axes_B.determinant() == Approx(1.0));
  CHECK(o.box.extents_m.x() == Approx(0.10).margin(0.01));
  CHECK(o.box.extents_m.y() == Approx(0.05).margin(0.01));
  CHECK(o.box.extents_m.z() == Approx(0.07).margin(0.006));
  CHECK((o.box.center_B.head<2>() - Eigen::Vector2d(0.60, 0.05)).norm() < 0.006);
  CHECK((o.centroid_B.head<2>() - Eigen::Vector2d(0.60, 0.05)).norm() < 0.01);
  // Rich hull: reaches down to the table, and every vertex lies on the inner side of every triangle.
  REQUIRE(o.hull.triangles.size() >= 4);
  double min_h = 1, max_h = -1;
  for (const auto& v : o.hull.vertices) {
    min_h = std::min(min_h, r.scene.table.Height(v));
    max_h = std::max(max_h, r.scene.table.Height(v));
  }
  CHECK(std::abs(min_h) < 1e-4);
  CHECK(max_h == Approx(0.07).margin(0.012));  // the highest noisy point
  for (const auto& t : o.hull.triangles) {
    const Eigen::Vector3d& a = o.hull.vertices[t[0]];
    const Eigen::Vector3d normal = (o.hull.vertices[t[1]] - a).cross(o.hull.vertices[t[2]] - a);
    for (const auto& v : o.hull.vertices) CHECK(normal.dot(v - a) <= 1e-9);
  }
}

TEST_CASE("The same frame gives the same segmentation", "[perception]") {
  const sim::Scene scene = MakeScene({Box(0, 0.50, -0.10, {0.05, 0.05, 0.05}), Box(1, 0.56, -0.10, {0.06, 0.05, 0.09}),
                                      Cylinder(2, 0.70, 0.15, 0.035, 0.12)});
  const DepthFrame f = RayCastFrame(scene, 31);
  const SegmentationResult a = SegmentTabletop(f, SegmentationConfig{});
  const SegmentationResult b = SegmentTabletop(f, SegmentationConfig{});
  REQUIRE(a.status == PerceptionStatus::kOk);
  CHECK(a.object_pixels == b.object_pixels);
  CHECK(a.scene.table.normal_B == b.scene.table.normal_B);
  CHECK(a.scene.table.offset_m == b.scene.table.offset_m);
  REQUIRE(a.scene.objects.size() == b.scene.objects.size());
  for (std::size_t i = 0; i < a.scene.objects.size(); ++i) {
    CHECK(a.scene.objects[i].hull.vertices == b.scene.objects[i].hull.vertices);
    CHECK(a.scene.objects[i].box.center_B == b.scene.objects[i].box.center_B);
  }
}

TEST_CASE("Optional voxel down-sampling keeps the objects", "[perception]") {
  const sim::Scene scene = MakeScene({Box(0, 0.55, 0.0, {0.06, 0.06, 0.06}), Cylinder(1, 0.75, 0.1, 0.03, 0.1)});
  const DepthFrame f = RayCastFrame(scene, 41);
  SegmentationConfig config;
  config.input_voxel_m = 0.004;
  config.min_points_per_object = 100;
  const SegmentationResult r = SegmentTabletop(f, config);
  REQUIRE(r.status == PerceptionStatus::kOk);
  const SegmentationResult full = SegmentTabletop(f, SegmentationConfig{});
  CHECK(r.input_pixels.size() < 0.7 * full.input_pixels.size());
  const SegmentationEvaluation e = EvaluateSegmentation(f, r);
  CHECK(e.found_objects == 2);
  CHECK(e.matched_objects == 2);
}

TEST_CASE("Tall objects far off the optical axis stay whole (side fragments merged)", "[perception]") {
  const sim::Scene scene = MakeScene({Box(0, 0.36, 0.36, {0.05, 0.05, 0.12}, 0.3), Cylinder(1, 0.93, -0.38, 0.03, 0.13),
                                      Box(2, 0.40, -0.38, {0.04, 0.07, 0.11}, 1.0)});
  const DepthFrame f = RayCastFrame(scene, 51);
  const SegmentationResult merged = SegmentTabletop(f, SegmentationConfig{});
  REQUIRE(merged.status == PerceptionStatus::kOk);
  const SegmentationEvaluation e = EvaluateSegmentation(f, merged);
  CHECK(e.found_objects == 3);
  CHECK(e.matched_objects == 3);
  CHECK(e.over_segmented_objects == 0);
  SegmentationConfig plain;
  plain.merge_side_fragments = false;
  const SegmentationResult split = SegmentTabletop(f, plain);
  INFO("without merging: " << split.scene.objects.size() << " objects, " << merged.num_merged_fragments << " fragments merged");
  CHECK(merged.num_merged_fragments > 0);
  CHECK(split.num_merged_fragments == 0);
}
