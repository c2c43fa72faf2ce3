// `declutter run`, `replay`, `batch` and `merge` end to end: records, exit codes, determinism.

#include <catch2/catch.hpp>

#include <algorithm>

#include "common/config_fields.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "control/executor.h"
#include "tests/tools/declutter_cli.h"

using namespace declutter;
using declutter::testing::Declutter;
using declutter::testing::Tmp;

TEST_CASE("declutter run rejects bad input with exit code 2", "[tools]") {
  auto r = Declutter("run");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("--scene") != std::string::npos);
  r = Declutter("run --scene /nonexistent.json");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("/nonexistent.json") != std::string::npos);
  r = Declutter("run --random 3 --push sideways");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("push") != std::string::npos);
  const std::string config = Tmp("bad_executor_config.json");
  WriteTextFile(config, R"({"max_actions": 3, "max_state_repeat": 2})");
  r = Declutter("run --random 2 --config " + config);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("$.max_state_repeat") != std::string::npos);
}

TEST_CASE("declutter run records an episode and replay reproduces it exactly", "[tools]") {
  const std::string out = Tmp("run_episode");


  // Ground-truth perception keeps this test short; the depth path's reproducibility is tested in
  // tests/control/episode_determinism_test.cc and measured under load by tools/replay_under_load.sh.
  auto r = Declutter("run --random 2 --seed 4 --perception ground-truth --images --out " + out);
  INFO(r.output);
  REQUIRE((r.exit_code == 0 || r.exit_code == 3));
  const nlohmann::json record = LoadJsonFile(out + "/episode.json");
  CHECK(record.at("seed") == 4);
  CHECK(record.contains("config_hash"));
  CHECK(record.contains("build_revision"));
  // The effective config holds every field, the nested configs' too, and reads back as itself.
  const nlohmann::json& effective = record.at("effective_config");
  CHECK(effective.at("perception") == "ground-truth");
  CHECK(effective.at("predicates").at("grasp_clearance_m") == 0.01);
  CHECK(effective.at("predicates").at("geometry").contains("push_step_m"));
  CHECK(effective.at("motion").at("ik").contains("max_attempts"));
  CHECK(effective.at("segmentation").contains("voxel_resolution_m"));
  CHECK(ConfigToJson(ConfigFromJson<control::ExecutorConfig>(effective, "episode.json")) == effective);
  CHECK(record.at("scene").at("objects").size() == 2);
  CHECK(record.at("metrics").at("objects_start") == 2);
  CHECK(!record.at("steps").empty());
  CHECK(!declutter::testing::Slurp(out + "/contact_sheet.png").empty());
  CHECK(!declutter::testing::Slurp(out + "/step_000.pddl").empty());
  r = Declutter("replay " + out + "/episode.json --out " + out + ".replay");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("reproduced exactly") != std::string::npos);
}

TEST_CASE("declutter batch runs disjoint shards that merge into one summary", "[tools]") {
  const std::string a = Tmp("batch_shard0"), b = Tmp("batch_shard1");
  std::system(("rm -rf " + a + " " + b).c_str());
  auto r0 = Declutter("batch --count 2 --objects 1..1 --seed 7 --shard 0/2 --out " + a + " --perception ground-truth");
  auto r1 = Declutter("batch --count 2 --objects 1..1 --seed 7 --shard 1/2 --out " + b + " --perception ground-truth");
  INFO(r0.output << r1.output);
  CHECK(r0.exit_code == 0);
  CHECK(r1.exit_code == 0);
  const std::string la = declutter::testing::Slurp(a + "/results.jsonl"), lb = declutter::testing::Slurp(b + "/results.jsonl");
  REQUIRE(std::count(la.begin(), la.end(), '\n') == 1);
  REQUIRE(std::count(lb.begin(), lb.end(), '\n') == 1);
  CHECK(ParseJson(la.substr(0, la.find('\n')), "a").at("seed") == 7);
  CHECK(ParseJson(lb.substr(0, lb.find('\n')), "b").at("seed") == 8);
  const auto m = Declutter("merge " + a + " " + b);
  INFO(m.output);
  CHECK(m.exit_code == 0);
  CHECK(m.output.find("episodes: 2") != std::string::npos);
  CHECK(Declutter("batch --count 2 --shard 2/2 --out " + a).exit_code == 2);
}

TEST_CASE("declutter run: an empty table seen while an object remains is missed_objects, not cleared", "[tools]") {
  // A 4 mm plate (6 x 10 cm, removable) lies within the table plane's RANSAC tolerance: the
  // segmentation sees an empty table, the simulator's ground truth an object on it.
  const std::string scene = Tmp("plate_scene.json"), out = Tmp("plate_episode");
  WriteTextFile(scene, R"({"name": "plate", "objects": [
    {"id": 0, "shape": "box", "size_m": [0.06, 0.10, 0.004], "position_m": [0.55, 0.0, 0.002]}]})");
  auto r = Declutter("run --scene " + scene + " --seed 0 --out " + out);
  INFO(r.output);
  CHECK(r.exit_code == 3);
  const nlohmann::json record = LoadJsonFile(out + "/episode.json");
  CHECK(record.at("outcome") == "missed_objects");
  CHECK(record.at("steps").back().at("missed_objects") == nlohmann::json::array({0}));
  const nlohmann::json& m = record.at("metrics");
  CHECK(m.at("perceived_start") == 0);
  CHECK(m.at("objects_start") == 1);
  CHECK(m.at("removable_start") == 1);
  CHECK(m.at("removed_removable") == 0);
  // The same scene with ground-truth perception sees the plate (and tries it).
  r = Declutter("run --scene " + scene + " --seed 0 --perception ground-truth --max-actions 1 --out " + out + "_gt");
  CHECK(LoadJsonFile(out + "_gt/episode.json").at("outcome") != "missed_objects");
}

TEST_CASE("declutter run: the action budget comes from the objects perceived at the first frame", "[tools]") {
  // Two objects seen, so 3 x 2 + 5 = 11 actions at most, whatever the ground truth holds.
  const std::string out = Tmp("budget_episode");
  auto r = Declutter("run --scene " + declutter::DataPath("scenes/adjacent_pair.json") + " --seed 0 --out " + out);
  INFO(r.output);
  const nlohmann::json record = LoadJsonFile(out + "/episode.json");
  const int perceived = record.at("metrics").at("perceived_start");
  CHECK(perceived == 2);
  CHECK(record.at("metrics").at("actions").get<int>() <= 3 * perceived + 5);
  CHECK(record.at("effective_config").at("max_actions") == 0);
}

TEST_CASE("declutter run --object-set thesis makes a scene of the thesis' lab objects", "[tools]") {
  const std::string out = Tmp("thesis_set_episode");
  auto r = Declutter("run --random 4 --seed 2 --object-set thesis --perception ground-truth --out " + out);
  INFO(r.output);
  CHECK((r.exit_code == 0 || r.exit_code == 3));
  const nlohmann::json record = LoadJsonFile(out + "/episode.json");
  CHECK(record.at("scene").at("generator").at("object_set") == "thesis");
  for (const auto& o : record.at("scene").at("objects")) CHECK(o.contains("removable"));
  r = Declutter("run --random 4 --object-set lab");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("--object-set") != std::string::npos);
  r = Declutter("run --random 4 --object-set thesis --too-wide 0.3");
  CHECK(r.exit_code == 2);
}

TEST_CASE("declutter run: --kinect-config and --generator-config reach the episode, its record and replay", "[tools]") {
  const std::string kinect = Tmp("kinect_no_lateral.json"), generator = Tmp("generator_cylinders.json");
  WriteTextFile(kinect, R"({"noise": {"lateral_noise": false, "axial_noise": false}})");
  WriteTextFile(generator, R"({"cylinder_fraction": 1.0})");
  const std::string out = Tmp("configs_episode");
  std::system(("rm -rf " + out + " " + out + ".replay").c_str());
  // Depth perception: the Kinect's noise decides the segments, so a replay that dropped the
  // recorded Kinect config would diverge at the first step's objects.
  auto r = Declutter("run --random 1 --seed 2 --max-actions 1 --kinect-config " + kinect + " --generator-config " + generator +
                     " --out " + out);
  INFO(r.output);
  REQUIRE((r.exit_code == 0 || r.exit_code == 3));
  const nlohmann::json record = LoadJsonFile(out + "/episode.json");
  CHECK(record.at("kinect").at("noise").at("lateral_noise") == false);
  CHECK(record.at("kinect").at("noise").at("axial_noise") == false);
  CHECK(record.at("kinect").at("noise").at("enabled") == true);
  CHECK(record.at("scene").at("objects").at(0).at("shape") == "cylinder");  // every object a cylinder
  r = Declutter("replay " + out + "/episode.json --out " + out + ".replay");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("reproduced exactly") != std::string::npos);

  // Bad files and misplaced options: exit 2 naming the file and the field.
  const std::string bad = Tmp("kinect_bad.json");
  WriteTextFile(bad, R"({"noise": {"lateral": false}})");
  r = Declutter("run --random 1 --kinect-config " + bad);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("kinect_bad.json") != std::string::npos);
  CHECK(r.output.find("lateral") != std::string::npos);
  r = Declutter("run --scene " + declutter::DataPath("scenes/adjacent_pair.json") + " --generator-config " + generator);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("--generator-config") != std::string::npos);

  // A batch validates both files before any episode and hashes their contents.
  const std::string batch = Tmp("configs_batch");
  std::system(("rm -rf " + batch).c_str());
  r = Declutter("batch --count 1 --objects 1..1 --seed 2 --perception ground-truth --generator-config " + generator +
                " --kinect-config " + kinect + " --out " + batch);
  INFO(r.output);
  CHECK(r.exit_code == 0);
  const nlohmann::json info = LoadJsonFile(batch + "/batch.json");
  CHECK(info.at("config").at("files").at("generator_config").at("cylinder_fraction") == 1.0);
  CHECK(info.at("config").at("files").at("kinect_config").at("noise").at("lateral_noise") == false);
  r = Declutter("batch --count 1 --objects 1..1 --seed 2 --kinect-config " + bad + " --out " + batch + "_bad");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("kinect_bad.json") != std::string::npos);
}
