// The seeded clutter generator: determinism, settled scenes at rest, the clutter it promises.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/json_reader.h"
#include "sim/scene_generator.h"
#include "sim/scene_geometry.h"
#include "sim/scene_io.h"
#include "sim/world.h"

using namespace declutter;
using namespace declutter::sim;

namespace {

GeneratorResult Generate(int n, std::uint64_t seed, int unreachable = 0) {
  GeneratorConfig c;
  c.num_objects = n;
  c.num_unreachable = unreachable;
  return GenerateScene(c, seed, DefaultWorldSpec());
}

bool TooWide(const SceneObject& o) {
  return o.shape == ShapeType::kCylinder ? 2 * o.radius_m > 0.07 : std::min(o.size_m.x(), o.size_m.y()) > 0.07;
}

}  // namespace

TEST_CASE("Generator: same seed gives identical text, different seeds differ", "[sim][generator]") {
  const GeneratorResult a = Generate(8, 1), b = Generate(8, 1), c = Generate(8, 2);
  REQUIRE(a.complete);
  REQUIRE(c.complete);
  CHECK(SceneToText(a.scene) == SceneToText(b.scene));
  CHECK(SceneToText(a.scene) != SceneToText(c.scene));
  CHECK(a.scene.generator["seed"] == 1);
  CHECK(a.scene.objects.size() == 8);
}

TEST_CASE("Generator: settled scenes are valid, at rest, and cluttered", "[sim][generator]") {
  for (std::uint64_t seed : {1, 2, 3}) {
    INFO("seed " << seed);
    const GeneratorResult r = Generate(8, seed);
    REQUIRE(r.complete);
    // The written file loads (no interpenetration beyond 1 mm, all over the table).
    const std::string text = SceneToText(r.scene);
    const Scene s = SceneFromJson(ParseJson(text, "gen.json"), "gen.json", DefaultWorldSpec());
    REQUIRE(s.objects.size() == 8);
    SimWorld world(s);
    const std::vector<Support> supports = FindSupports(world);
    const std::vector<Neighbour> nn = NearestNeighbours(world, 0.10);
    int stacked = 0, wide = 0, close = 0;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const SceneObject& o = s.objects[i];
      INFO("object " << o.id);
      CHECK((supports[i].on_table || !supports[i].on_objects.empty()));
      const double r_J1 = o.position_m.head<2>().norm();
      CHECK(r_J1 >= 0.3);
      CHECK(r_J1 <= 0.8);
      stacked += supports[i].on_objects.empty() ? 0 : 1;
      wide += TooWide(o) ? 1 : 0;
      close += nn[i].index >= 0 && nn[i].gap_m <= 0.03 ? 1 : 0;
      if (o.shape == ShapeType::kBox) {
        for (int k = 0; k < 3; ++k) CHECK((o.size_m[k] >= 0.03 - 1e-9 && o.size_m[k] <= 0.15 + 1e-9));
      } else {
        CHECK((o.radius_m >= 0.015 - 1e-9 && o.radius_m <= 0.05 + 1e-9));
        CHECK((o.height_m >= 0.04 - 1e-9 && o.height_m <= 0.12 + 1e-9));
      }
    }
    CHECK(stacked >= 1);
    CHECK(wide >= 1);
    CHECK(close >= 4);
    // At rest: simulating on moves nothing.
    const SettleResult settle = world.Settle(1.0, 0.01);
    CHECK(settle.settled);
    const Scene after = world.CurrentScene();
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      CHECK((after.objects[i].position_m - s.objects[i].position_m).norm() < 0.003);
    }
  }
}

TEST_CASE("Generator: unreachable objects lie on the table beyond reach", "[sim][generator]") {
  const GeneratorResult r = Generate(5, 11, 2);
  REQUIRE(r.complete);
  int far = 0;
  for (const SceneObject& o : r.scene.objects) {
    CHECK(r.scene.world.table.Contains(o.position_m.x(), o.position_m.y()));
    far += o.position_m.head<2>().norm() >= 0.9 ? 1 : 0;
  }
  CHECK(far == 2);
  CHECK(r.scene.generator["unreachable"] == 2);
}

TEST_CASE("Generator config is validated naming the field", "[sim][generator]") {
  GeneratorConfig c;
  c.num_objects = 21;
  CHECK_THROWS_WITH(ValidateConfig(c, "generator"), Catch::Contains("generator: $.num_objects"));
  c = GeneratorConfig{};
  c.num_unreachable = 7;
  CHECK_THROWS_WITH(ValidateConfig(c, "generator"), Catch::Contains("generator: $.num_unreachable"));
  CHECK_THROWS_WITH(GeneratorConfigOverSet(ParseJson(R"({"num_object": 3})", "g.json"), "g.json"),
                    Catch::Contains("g.json: $.num_object: unknown field"));
  CHECK_THROWS_WITH(GeneratorConfigOverSet(ParseJson(R"({"box_side_min_m": -1})", "g.json"), "g.json"),
                    Catch::Contains("g.json: $.box_side_min_m"));
  CHECK(GeneratorConfigOverSet(ParseJson(R"({"num_objects": 3, "cylinder_fraction": 0})", "g.json"), "g.json").num_objects == 3);
}

TEST_CASE("Generator: a too-wide share of 0 makes every object fit the gripper one way", "[sim][generator]") {
  GeneratorConfig c;
  c.num_objects = 8;
  c.too_wide_fraction = 0.0;
  for (std::uint64_t seed : {1, 2}) {
    INFO("seed " << seed);
    const GeneratorResult r = GenerateScene(c, seed, DefaultWorldSpec());
    REQUIRE(r.complete);
    for (const SceneObject& o : r.scene.objects) CHECK_FALSE(TooWide(o));
    // The rest of the clutter stays: something is still stacked.
    const SimWorld world(r.scene);
    const std::vector<Support> supports = FindSupports(world);
    CHECK(std::any_of(supports.begin(), supports.end(), [](const Support& s) { return !s.on_objects.empty(); }));
  }
}

TEST_CASE("Generator: narrow sides are drawn over the whole range, borderline widths common", "[sim][generator]") {
  // The default mix's size histogram over 12 scenes of 8 objects: every 1.5 cm bin of narrow side
  // from 3 to 12 cm is populated, and at least 15% of the objects are within 1.5 cm of the opening
  // (5.5-8.5 cm), where perception's few millimetres decide the grasp.
  const double opening = DefaultGripperDimensions().opening_width_m;
  std::vector<int> bins(8, 0);  // [3, 4.5), [4.5, 6), ... [13.5, 15] cm
  int total = 0, borderline = 0, removable = 0;
  for (std::uint64_t seed = 100; seed < 112; ++seed) {
    const GeneratorResult r = Generate(8, seed);
    for (const SceneObject& o : r.scene.objects) {
      const double w = NarrowHorizontalSideM(o);
      ++total;
      borderline += std::abs(w - opening) <= 0.015;
      removable += IsRemovable(o, DefaultGripperDimensions());
      bins[std::min(7, static_cast<int>((w - 0.03) / 0.015))]++;
    }
  }
  std::string histogram;
  for (int b : bins) histogram += std::to_string(b) + " ";
  INFO("narrow-side histogram (1.5 cm bins from 3 cm): " << histogram << "; borderline " << borderline << " of " << total);
  for (int b = 0; b < 6; ++b) CHECK(bins[b] > 0);
  CHECK(borderline >= 0.15 * total);
  // About a fifth of the objects are drawn wider than the opening both ways (not removable).
  CHECK(removable >= 0.65 * total);
  CHECK(removable <= 0.9 * total);
}

TEST_CASE("Generator: the thesis set is the thesis' lab objects in its clusters", "[sim][generator]") {
  GeneratorConfig c = GeneratorDefaults(ObjectSet::kThesis);
  int objects = 0, close = 0, scenes_with_stack = 0, not_removable = 0, upright_sizes_ok = 0;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    c.num_objects = 5;
    const GeneratorResult r = GenerateScene(c, seed, DefaultWorldSpec());
    REQUIRE(r.complete);
    CHECK(r.scene.generator["object_set"] == "thesis");
    const SimWorld world(r.scene);
    const std::vector<Support> supports = FindSupports(world);
    const std::vector<Neighbour> nn = NearestNeighbours(world, 0.10);
    bool stack = false;
    for (std::size_t i = 0; i < r.scene.objects.size(); ++i) {
      const SceneObject& o = r.scene.objects[i];
      ++objects;
      // Its sizes are those of a catalogue object, on any face.
      bool found = false;
      for (const CatalogueObject& k : ThesisCatalogue()) {
        if (k.cylinder != (o.shape == ShapeType::kCylinder)) continue;
        if (k.cylinder) {
          found |= std::abs(o.radius_m - k.x_m) < 1e-6 && std::abs(o.height_m - k.z_m) < 1e-6;
        } else {
          std::vector<double> a = {o.size_m.x(), o.size_m.y(), o.size_m.z()}, b = {k.x_m, k.y_m, k.z_m};
          std::sort(a.begin(), a.end());
          std::sort(b.begin(), b.end());
          found |= std::abs(a[0] - b[0]) < 1e-6 && std::abs(a[1] - b[1]) < 1e-6 && std::abs(a[2] - b[2]) < 1e-6;
        }
      }
      CHECK(found);
      upright_sizes_ok += found;
      close += nn[i].index >= 0 && nn[i].gap_m <= 0.031;
      stack |= !supports[i].on_objects.empty();
      not_removable += !IsRemovable(o, DefaultGripperDimensions());
    }
    scenes_with_stack += stack;
  }
  // Clusters: nearly every object has a neighbour within 3 cm; a box on a box in most scenes (a
  // stacked slot falls back to the table where no support fits it).
  CHECK(close >= objects - 4);
  CHECK(scenes_with_stack >= 2);
  CHECK(upright_sizes_ok == objects);
  // The catalogue's 8 cm cube and 7 cm flat wide box do not fit the gripper.
  CHECK(not_removable >= 1);
}

TEST_CASE("Generator: object sets by name", "[sim][generator]") {
  CHECK(ObjectSetFromString("thesis", "x") == ObjectSet::kThesis);
  CHECK_THROWS_WITH(ObjectSetFromString("lab", "--object-set"), Catch::Contains("--object-set") && Catch::Contains("\"lab\""));
  const GeneratorConfig c = GeneratorConfigOverSet(ParseJson(R"({"object_set": "thesis", "num_objects": 4})", "g.json"), "g.json");
  CHECK(c.object_set == ObjectSet::kThesis);
  CHECK(c.touching_probability > 0);
  CHECK(c.num_objects == 4);
  CHECK_THROWS_WITH(GeneratorConfigOverSet(ParseJson(R"({"object_set": "lab"})", "g.json"), "g.json"),
                    Catch::Contains("g.json: $.object_set"));
}
