// The simulator's ground truth for the metrics (issue 15): removed, dropped, toppled and disturbed on
// hand-made states of a real MuJoCo world, and which objects are removable.

#include <catch2/catch.hpp>

#include <cmath>

#include "common/gripper_dimensions.h"
#include "control/episode_metrics.h"
#include "control/ground_truth.h"
#include "sim/scene_geometry.h"
#include "sim/scene_io.h"
#include "sim/sim_ground_truth.h"
#include "sim/world.h"

using namespace declutter;

namespace {

sim::SceneObject Box(int id, Eigen::Vector3d size, Eigen::Vector3d position) {
  sim::SceneObject o;
  o.id = ObjectId(id);
  o.size_m = size;
  o.position_m = position;
  return o;
}

// Three boxes on the table: a 6 cm-wide long box (removable), an 8 cm cube (not), a 5 cm cube.
sim::Scene ThreeBoxes() {
  sim::Scene s;
  s.name = "three_boxes";
  s.world = DefaultWorldSpec();
  s.objects = {Box(0, {0.15, 0.06, 0.06}, {0.55, 0.0, 0.03}), Box(1, {0.08, 0.08, 0.08}, {0.55, 0.15, 0.04}),
               Box(2, {0.05, 0.05, 0.05}, {0.45, -0.15, 0.025})};
  return s;
}

const control::TrueObject& ById(const std::vector<control::TrueObject>& v, int id) {
  for (const auto& t : v)
    if (t.id == ObjectId(id)) return t;
  FAIL("no object " << id);
  return v.front();
}

}  // namespace

TEST_CASE("Ground truth: places, removable, toppled and disturbed on hand-made states", "[sim][ground_truth]") {
  const sim::Scene scene = ThreeBoxes();
  sim::SimWorld world(scene);
  const sim::SimGroundTruth truth(&world);
  const std::vector<control::TrueObject> before = truth.Objects();
  REQUIRE(before.size() == 3);
  for (const auto& t : before) {
    CHECK(t.place == control::ObjectPlace::kOnTable);
    CHECK(t.upright);
  }
  // Removable from the geometry: the 8 cm cube does not fit the 7 cm opening.
  CHECK(ById(before, 0).removable);
  CHECK_FALSE(ById(before, 1).removable);
  CHECK(ById(before, 2).removable);

  // Move object 0 into the bin, drop object 2 on the floor, topple object 1 onto its side.
  sim::Scene moved = scene;
  const BinSpec& bin = scene.world.bin;
  moved.objects[0].position_m = Eigen::Vector3d(bin.center_m.x(), bin.center_m.y(), bin.floor_z_m + 0.03);
  moved.objects[2].position_m = Eigen::Vector3d(1.3, 0.0, scene.world.floor_z_m + 0.025);
  moved.objects[1].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  world.RestoreObjects(moved);
  world.Forward();
  const std::vector<control::TrueObject> after = truth.Objects();
  CHECK(ById(after, 0).place == control::ObjectPlace::kInBin);
  CHECK(ById(after, 1).place == control::ObjectPlace::kOnTable);
  CHECK(ById(after, 2).place == control::ObjectPlace::kOffTable);
  CHECK_FALSE(ById(after, 1).upright);
  CHECK(ById(after, 1).removable == ById(before, 1).removable);  // decided at the start

  // Object 0 was the target: its move is no disturbance; the topple and the fall are.
  const auto d = control::FindDisturbances(before, after, ObjectId(0), 0.02, 0.26);
  REQUIRE(d.size() == 2);
  CHECK(d[0].id == ObjectId(1));
  CHECK(d[0].toppled);
  CHECK(d[0].turned_rad == Approx(M_PI / 2).margin(1e-6));
  CHECK(d[1].id == ObjectId(2));
  CHECK_FALSE(d[1].toppled);
  CHECK(d[1].moved_m > 0.5);
}

TEST_CASE("Ground truth: the disturbance and toppled thresholds", "[sim][ground_truth]") {
  const sim::Scene scene = ThreeBoxes();
  sim::SimWorld world(scene);
  const sim::SimGroundTruth truth(&world);
  const std::vector<control::TrueObject> before = truth.Objects();
  auto after_moving = [&](int index, const Eigen::Vector3d& shift, double tilt_rad) {
    sim::Scene moved = scene;
    moved.objects[index].position_m += shift;
    moved.objects[index].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitY()));
    world.RestoreObjects(moved);
    world.Forward();
    return truth.Objects();
  };
  // 1.5 cm is below the 2 cm threshold, 2.5 cm above it.
  CHECK(control::FindDisturbances(before, after_moving(2, {0.015, 0, 0}, 0), ObjectId(0), 0.02, 0.26).empty());
  CHECK(control::FindDisturbances(before, after_moving(2, {0.025, 0, 0}, 0), ObjectId(0), 0.02, 0.26).size() == 1);
  // Tilted 40 deg: turned (disturbed) but not toppled; 50 deg: toppled (kToppledTiltRad = 45 deg).
  const auto tilted = after_moving(2, {0, 0, 0.01}, 40 * M_PI / 180);
  CHECK(ById(tilted, 2).upright);
  const auto d40 = control::FindDisturbances(before, tilted, ObjectId(0), 0.02, 0.26);
  REQUIRE(d40.size() == 1);
  CHECK_FALSE(d40[0].toppled);
  const auto fallen = after_moving(2, {0, 0, 0.01}, 50 * M_PI / 180);
  CHECK_FALSE(ById(fallen, 2).upright);
  CHECK(control::kToppledTiltRad == Approx(M_PI / 4));
}

TEST_CASE("Removable objects: the narrow horizontal side against the opening and the fit clearance", "[sim][ground_truth]") {
  const GripperDimensions g = DefaultGripperDimensions();
  const double limit = g.opening_width_m - g.grasp_fit_clearance_m;
  sim::SceneObject box = Box(0, {0.15, limit, 0.06}, {0.55, 0, 0.03});
  CHECK(sim::NarrowHorizontalSideM(box) == Approx(limit));
  CHECK(sim::IsRemovable(box, g));
  box.size_m.y() = limit + 0.001;
  CHECK_FALSE(sim::IsRemovable(box, g));
  // Turned about the vertical: the same shadow width.
  box.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  CHECK(sim::NarrowHorizontalSideM(box) == Approx(limit + 0.001));
  // On a side face (6 x 8 x 4 box standing on its 6 x 4 face, 8 cm up): narrow side 4 cm.
  sim::SceneObject side = Box(1, {0.06, 0.08, 0.04}, {0.55, 0, 0.04});
  side.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  CHECK(sim::NarrowHorizontalSideM(side) == Approx(0.04));
  // Cylinders: the diameter upright, the smaller of diameter and length lying down.
  sim::SceneObject cyl;
  cyl.shape = sim::ShapeType::kCylinder;
  cyl.radius_m = 0.03;
  cyl.height_m = 0.05;
  CHECK(sim::NarrowHorizontalSideM(cyl) == Approx(0.06));
  cyl.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  CHECK(sim::NarrowHorizontalSideM(cyl) == Approx(0.05));
  // A box tilted by 30 deg about its long axis: its shadow is wider than its side.
  sim::SceneObject tilted = Box(2, {0.15, 0.06, 0.06}, {0.55, 0, 0.05});
  tilted.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitX()));
  CHECK(sim::NarrowHorizontalSideM(tilted) == Approx(0.06 * std::cos(M_PI / 6) + 0.06 * std::sin(M_PI / 6)));
}

TEST_CASE("Scene files record whether each object is removable and reject a contradiction", "[sim][scene_io]") {
  const sim::Scene scene = ThreeBoxes();
  const nlohmann::json j = nlohmann::json::parse(sim::SceneToText(scene));
  CHECK(j["objects"][0]["removable"] == true);
  CHECK(j["objects"][1]["removable"] == false);
  nlohmann::json bad = j;
  bad["objects"][1]["removable"] = true;
  CHECK_THROWS_WITH(sim::SceneFromJson(bad, "s.json", DefaultWorldSpec()),
                    Catch::Contains("s.json: $.objects[1].removable") && Catch::Contains("narrow horizontal side"));
  // Without the field the file still loads.
  nlohmann::json plain = j;
  for (auto& o : plain["objects"]) o.erase("removable");
  CHECK(sim::SceneFromJson(plain, "s.json", DefaultWorldSpec()).objects.size() == 3);
}
