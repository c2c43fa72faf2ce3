// Scene files: validation with JSON paths, deterministic writing, overrides, the hand-made scenes.

#include <catch2/catch.hpp>

#include <string>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "sim/scene_geometry.h"
#include "sim/scene_io.h"
#include "sim/world.h"

using namespace declutter;
using namespace declutter::sim;

namespace {

const char* kGood = R"({
  "name": "t",
  "objects": [
    {"id": 0, "shape": "box", "size_m": [0.06, 0.06, 0.06], "position_m": [0.55, -0.04, 0.03]},
    {"id": 1, "shape": "cylinder", "radius_m": 0.03, "height_m": 0.08, "position_m": [0.55, 0.04, 0.04],
     "orientation_wxyz": [1, 0, 0, 0], "mass_kg": 0.3, "friction": 0.7, "rgba": [0.1, 0.2, 0.3, 1]}
  ]
})";

Scene Parse(const std::string& text) {
  return SceneFromJson(ParseJson(text, "t.json"), "t.json", DefaultWorldSpec());
}

/// Replaces the first occurrence of `from` in kGood by `to` and expects BadInput mentioning `where`.
void ExpectBad(const std::string& from, const std::string& to, const std::string& where) {
  std::string text = kGood;
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  text.replace(pos, from.size(), to);
  INFO("edit: " << from << " -> " << to);
  try {
    Parse(text);
    FAIL("expected BadInput mentioning " << where);
  } catch (const BadInput& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find(where) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("Scene loader reads a good scene with defaults", "[sim][scene]") {
  const Scene s = Parse(kGood);
  REQUIRE(s.objects.size() == 2);
  CHECK(s.name == "t");
  CHECK(s.objects[0].shape == ShapeType::kBox);
  CHECK(s.objects[0].mass_kg == SceneObject().mass_kg);
  CHECK(s.objects[1].shape == ShapeType::kCylinder);
  CHECK(s.objects[1].radius_m == 0.03);
  CHECK(s.objects[1].friction == 0.7);
  CHECK(s.objects[1].rgba[2] == 0.3);
  CHECK(s.generator.is_null());
}

TEST_CASE("Scene loader rejects each kind of bad input naming the field", "[sim][scene]") {
  ExpectBad("\"name\": \"t\"", "\"name\": \"t\", \"colour\": 1", "t.json: $.colour: unknown field");
  ExpectBad("\"position_m\": [0.55, -0.04", "\"sise_m\": 1, \"position_m\": [0.55, -0.04", "$.objects[0].sise_m: unknown field");
  ExpectBad("\"size_m\": [0.06, 0.06, 0.06]", "\"size_m\": [0.06, -0.06, 0.06]", "$.objects[0].size_m[1]: must be > 0");
  ExpectBad("\"size_m\": [0.06, 0.06, 0.06]", "\"size_m\": [0.06, 0.06]", "$.objects[0].size_m");
  ExpectBad("\"size_m\": [0.06, 0.06, 0.06]", "\"size_m\": \"big\"", "$.objects[0].size_m");
  ExpectBad("\"radius_m\": 0.03", "\"radius_m\": 0", "$.objects[1].radius_m: must be > 0");
  ExpectBad("\"height_m\": 0.08", "\"height_m\": \"tall\"", "$.objects[1].height_m: expected a number");
  ExpectBad("\"id\": 1", "\"id\": 0", "$.objects[1].id: duplicate id 0");
  ExpectBad("\"id\": 1", "\"id\": 1.5", "$.objects[1].id: expected an integer");
  ExpectBad("\"id\": 1", "\"id\": -3", "$.objects[1].id: must be >= 0");
  ExpectBad("\"shape\": \"cylinder\"", "\"shape\": \"sphere\"", "$.objects[1].shape: must be \"box\" or \"cylinder\"");
  ExpectBad("\"radius_m\": 0.03,", "\"radius_m\": 0.03, \"size_m\": [1, 1, 1],", "$.objects[1].size_m: not a field of a cylinder");
  ExpectBad("\"mass_kg\": 0.3", "\"mass_kg\": 0", "$.objects[1].mass_kg: must be > 0");
  ExpectBad("\"friction\": 0.7", "\"friction\": -1", "$.objects[1].friction: must be > 0");
  ExpectBad("\"rgba\": [0.1, 0.2, 0.3, 1]", "\"rgba\": [0.1, 2, 0.3, 1]", "$.objects[1].rgba[1]: must be in");
  ExpectBad("\"orientation_wxyz\": [1, 0, 0, 0]", "\"orientation_wxyz\": [1, 1, 0, 0]", "$.objects[1].orientation_wxyz: must be a unit quaternion");
  ExpectBad("\"position_m\": [0.55, -0.04, 0.03]", "\"position_m\": [0.55, -0.04]", "$.objects[0].position_m");
  ExpectBad("\"position_m\": [0.55, -0.04, 0.03]", "\"size\": 1", "$.objects[0].position_m: missing required field");
  ExpectBad("\"objects\": [", "\"objects\": 5, \"x\": [", "$.objects: expected an array");
  // Geometry: off the table, below the top, interpenetrating another object.
  ExpectBad("[0.55, -0.04, 0.03]", "[1.2, -0.04, 0.03]", "$.objects[0] (id 0).position_m: (1.2, -0.04) is not over the table top");
  ExpectBad("[0.55, -0.04, 0.03]", "[0.55, -0.04, 0.02]", "$.objects[0] (id 0).position_m: the object reaches 10.00 mm below the table top");
  ExpectBad("[0.55, -0.04, 0.03]", "[0.55, -0.0, 0.03]", "$.objects[0] (id 0): interpenetrates $.objects[1] (id 1)");
  // Overrides.
  ExpectBad("\"name\": \"t\"", "\"name\": \"t\", \"table\": {\"centre_m\": [0, 0]}", "$.table.centre_m: unknown field");
  ExpectBad("\"name\": \"t\"", "\"name\": \"t\", \"bin\": {\"center_m\": [0.6, 0.0], \"floor_z_m\": -0.1}", "$.bin: the bin overlaps the table");
}

TEST_CASE("Interpenetration within 1 mm is accepted, beyond it rejected", "[sim][scene]") {
  // Two boxes side by side along y: 0.06 wide, centres 0.06 - overlap apart.
  auto pair = [](double overlap_m) {
    const double y = 0.5 * (0.06 - overlap_m);
    return std::string(R"({"objects": [
      {"id": 0, "shape": "box", "size_m": [0.06, 0.06, 0.06], "position_m": [0.55, )") + std::to_string(-y) + R"(, 0.03]},
      {"id": 1, "shape": "box", "size_m": [0.06, 0.06, 0.06], "position_m": [0.55, )" + std::to_string(y) + R"(, 0.03]}]})";
  };
  CHECK_NOTHROW(Parse(pair(0.0)));
  CHECK_NOTHROW(Parse(pair(0.0008)));
  CHECK_THROWS_AS(Parse(pair(0.0015)), BadInput);
}

TEST_CASE("Scene text is deterministic and round-trips", "[sim][scene]") {
  Scene s = Parse(kGood);
  s.generator = {{"seed", 5}, {"objects", 2}};
  const std::string a = SceneToText(s), b = SceneToText(s);
  CHECK(a == b);
  const Scene back = SceneFromJson(ParseJson(a, "a.json"), "a.json", DefaultWorldSpec());
  CHECK(SceneToText(back) == a);
  REQUIRE(back.objects.size() == 2);
  CHECK(back.objects[1].position_m.isApprox(s.objects[1].position_m, 1e-9));
  CHECK(back.generator["seed"] == 5);
  // No overrides written for the default world.
  CHECK(a.find("\"table\"") == std::string::npos);
}

TEST_CASE("An object at the removable boundary round-trips with its removable flag", "[sim][scene]") {
  // Narrow side 1e-8 m under the bound (opening - fit clearance), tilted about its long axis by
  // 1.8e-7 rad: removable as computed, but the quaternion's 7 printed decimals tilt it by 2e-7 rad,
  // which widens its shadow past the bound. The flag must be decided on the object as written.
  const GripperDimensions g = DefaultGripperDimensions();
  const double bound = g.opening_width_m - g.grasp_fit_clearance_m;
  Scene s = Parse(kGood);
  SceneObject& o = s.objects[0];
  o.shape = ShapeType::kBox;
  o.size_m = Eigen::Vector3d(0.15, bound - 1e-8, 0.06);
  o.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.8e-7, Eigen::Vector3d::UnitX()));
  REQUIRE(IsRemovable(o, g));
  const std::string text = SceneToText(s);
  Scene back;
  REQUIRE_NOTHROW(back = SceneFromJson(ParseJson(text, "boundary.json"), "boundary.json", DefaultWorldSpec()));
  const bool written = ParseJson(text, "boundary.json").at("objects").at(0).at("removable").get<bool>();
  CHECK(written == IsRemovable(back.objects[0], g));
}

TEST_CASE("Table and bin pose overrides", "[sim][scene]") {
  const std::string text = R"({"objects": [
      {"id": 0, "shape": "box", "size_m": [0.06, 0.06, 0.06], "position_m": [1.40, 0.0, 0.13]}],
      "table": {"center_m": [1.3, 0.0], "top_z_m": 0.1}, "bin": {"center_m": [0.05, 0.62], "floor_z_m": -0.3}})";
  const Scene s = Parse(text);
  CHECK(s.world.table.center_m.x() == 1.3);
  CHECK(s.world.table.top_z_m == 0.1);
  CHECK(s.world.bin.center_m.y() == 0.62);
  const SimWorld world(s);
  const int table = mj_name2id(world.model(), mjOBJ_GEOM, "table_top");
  CHECK(world.model()->geom_pos[3 * table] == Approx(1.3));
  CHECK(world.model()->geom_pos[3 * table + 2] + world.model()->geom_size[3 * table + 2] == Approx(0.1));
  // The override is written back and reads the same.
  const std::string saved = SceneToText(s);
  CHECK(saved.find("\"table\": {\"center_m\":[1.3,0.0],\"top_z_m\":0.1}") != std::string::npos);
  CHECK(SceneToText(Parse(saved)) == saved);
  // The same object off the default table is rejected.
  CHECK_THROWS_AS(Parse(R"({"objects": [{"id": 0, "shape": "box", "size_m": [0.06, 0.06, 0.06], "position_m": [1.40, 0.0, 0.03]}]})"),
                  BadInput);
}

TEST_CASE("Hand-made scenes load and are at rest", "[sim][scene]") {
  for (const char* name : {"isolated_box", "adjacent_pair", "stack", "thesis_fig1_5", "unreachable"}) {
    INFO(name);
    const Scene s = LoadScene(DataPath(std::string("scenes/") + name + ".json"));
    CHECK(s.name == name);
    SimWorld world(s);
    const SettleResult r = world.Settle(1.0, 0.01);
    CHECK(r.settled);
    CHECK(r.status == SimStatus::kOk);
    const Scene after = world.CurrentScene();
    const std::vector<Support> supports = FindSupports(world);
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      INFO("object " << s.objects[i].id);
      CHECK((after.objects[i].position_m - s.objects[i].position_m).norm() < 0.003);
      CHECK(supports[i].supported());
    }
  }
  // Who rests on whom.
  const Scene stack = LoadScene(DataPath("scenes/stack.json"));
  SimWorld world(stack);
  const std::vector<Support> sup = FindSupports(world);
  CHECK(sup[0].on_table);
  CHECK(sup[1].on_objects == std::vector<int>{0});
  CHECK_FALSE(sup[1].on_table);
  // The adjacent pair is 1 cm apart.
  const Scene pair = LoadScene(DataPath("scenes/adjacent_pair.json"));
  const std::vector<Neighbour> nn = NearestNeighbours(SimWorld(pair));
  CHECK(nn[0].index == 1);
  CHECK(nn[0].gap_m == Approx(0.01).margin(1e-4));
}
