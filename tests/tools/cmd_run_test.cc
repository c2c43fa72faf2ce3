// `declutter run`, `replay`, `batch` and `merge` end to end: records, exit codes, determinism.

#include <catch2/catch.hpp>

#include <algorithm>

#include "common/json_reader.h"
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
