// `declutter batch`, `merge` and their summaries, end to end on real episodes: every started
// episode is counted (killed, crashed, record-less), resumed batches add no duplicate lines, merge
// refuses duplicates and mixed configurations, one process and four shards give the same results,
// and `merge --compare` pairs two arms by seed. Plus the intervals against known values.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "common/stats.h"
#include "tests/tools/declutter_cli.h"

namespace {

using declutter::testing::CliRun;
using declutter::testing::Declutter;
using declutter::testing::Slurp;
using declutter::testing::Tmp;

std::vector<nlohmann::json> Lines(const std::string& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

nlohmann::json Json(const std::string& path) { return nlohmann::json::parse(Slurp(path)); }

void Clean(const std::string& dir) { REQUIRE(std::system(("rm -rf '" + dir + "'").c_str()) == 0); }

// Per seed, each line without its timing fields and directory.
std::map<std::uint64_t, nlohmann::json> BySeed(const std::string& path) {
  std::map<std::uint64_t, nlohmann::json> out;
  for (auto j : Lines(path)) {
    j.erase("dir");
    j.erase("process_wall_time_s");
    if (j.contains("metrics")) {
      j["metrics"].erase("wall_time_s");
      j["metrics"].erase("stage_time_s");
    }
    const std::uint64_t seed = j["seed"];
    REQUIRE(out.count(seed) == 0);
    out[seed] = j;
  }
  return out;
}

const char* kTiny = "--objects 1..3 --perception ground-truth";

}  // namespace

TEST_CASE("Wilson intervals match known values, and the bootstrap is deterministic and brackets its estimate") {
  using declutter::BootstrapRatio;
  using declutter::WilsonInterval;
  // Reference values of the Wilson score interval (z = 1.96).
  auto w = WilsonInterval(5, 10);
  CHECK(w.valid);
  CHECK(w.lo == Approx(0.2366).margin(1e-4));
  CHECK(w.hi == Approx(0.7634).margin(1e-4));
  w = WilsonInterval(0, 10);
  CHECK(w.lo == Approx(0.0).margin(1e-12));
  CHECK(w.hi == Approx(0.2775).margin(1e-4));
  w = WilsonInterval(10, 10);
  CHECK(w.lo == Approx(0.7225).margin(1e-4));
  CHECK(w.hi == Approx(1.0).margin(1e-12));
  w = WilsonInterval(81, 263);
  CHECK(w.lo == Approx(0.2553).margin(1e-3));
  CHECK(w.hi == Approx(0.3662).margin(1e-3));
  CHECK_FALSE(WilsonInterval(0, 0).valid);

  const std::vector<double> removed = {3, 2, 5, 1, 4, 4, 0, 6}, objects = {3, 4, 5, 2, 4, 6, 3, 6};
  const auto a = BootstrapRatio(removed, objects, 2000, 1), b = BootstrapRatio(removed, objects, 2000, 1);
  REQUIRE(a.valid);
  CHECK(a.lo == b.lo);
  CHECK(a.hi == b.hi);
  const double estimate = 25.0 / 33.0;
  CHECK(a.lo < estimate);
  CHECK(a.hi > estimate);
  CHECK(a.lo >= 0.0);
  CHECK(a.hi <= 1.0);
  const auto c = BootstrapRatio(removed, objects, 2000, 2);  // another seed: another (close) interval
  CHECK(std::abs(c.lo - a.lo) < 0.1);
  // Every scene alike: nothing to resample, the interval is the point.
  const auto d = BootstrapRatio({2, 2, 2}, {4, 4, 4}, 500, 1);
  CHECK(d.lo == Approx(0.5));
  CHECK(d.hi == Approx(0.5));
  CHECK_FALSE(BootstrapRatio({}, {}, 100, 1).valid);
}

TEST_CASE("batch: an episode killed before it wrote a record counts, with its batch's objects as not removed") {
  const std::string dir = Tmp("batch_killed");
  Clean(dir);
  // 1 ms: the episode's process is killed before it can even build its world.
  const CliRun r = Declutter("batch --count 1 --objects 4..4 --seed 3 --episode-timeout 0.001 --out " + dir);
  INFO(r.output);
  CHECK(r.exit_code == 1);
  const auto lines = Lines(dir + "/results.jsonl");
  REQUIRE(lines.size() == 1);
  CHECK(lines[0]["outcome"] == "killed_timeout");
  CHECK_FALSE(lines[0].contains("metrics"));
  const auto s = Json(dir + "/summary.json");
  CHECK(s["episodes"] == 1);
  CHECK(s["crashed"] == 1);
  CHECK(s["objects"] == 4);  // the batch's own count for seed 3
  CHECK(s["removable"] == 4);
  CHECK(s["removed"] == 0);
  CHECK(s["counted_from_batch"] == 1);
  CHECK(s["episodes_per_outcome"]["killed_timeout"] == 1);
  CHECK(r.output.find("killed_timeout 1") != std::string::npos);

  SECTION("a re-run keeps the failed line; --retry-failed replaces it, keeping the old one aside") {
    const CliRun again = Declutter("batch --count 1 --objects 4..4 --seed 3 --episode-timeout 0.001 --out " + dir);
    INFO(again.output);
    CHECK(again.output.find("1 failed one(s) kept") != std::string::npos);
    CHECK(Lines(dir + "/results.jsonl").size() == 1);
    const CliRun retry =
        Declutter("batch --count 1 --objects 4..4 --seed 3 --episode-timeout 0.001 --retry-failed --out " + dir);
    INFO(retry.output);
    CHECK(Lines(dir + "/results.jsonl").size() == 1);
    CHECK(Lines(dir + "/results.replaced.jsonl").size() == 1);
    CHECK(std::ifstream(dir + "/episodes/seed_3.prev_1/log.txt").good());
  }
}

TEST_CASE("batch: a crashed episode counts with the objects of its record and the batch exits 1") {
  const std::string dir = Tmp("batch_crashed");
  Clean(dir);
  // Kill the episode's process (SIGKILL, by the pid of the batch's child) once its record exists.
  const std::string bin = std::string(DECLUTTER_BINARY_DIR) + "/declutter";
  const std::string cmd = "(" + bin + " batch --count 1 --objects 6..6 --seed 11 --out " + dir + " > " + dir +
                          ".log 2>&1 & b=$!; for i in $(seq 1 1200); do [ -f " + dir +
                          "/episodes/seed_11/episode.json ] && break; sleep 0.1; done; kill -KILL $(pgrep -P $b); "
                          "wait $b; echo batch_exit=$?)";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  pclose(p);
  INFO(r.output << Slurp(dir + ".log"));
  CHECK(r.output.find("batch_exit=1") != std::string::npos);
  const auto lines = Lines(dir + "/results.jsonl");
  REQUIRE(lines.size() == 1);
  CHECK(lines[0]["outcome"] == "crashed");
  CHECK(lines[0]["signal"] == 9);
  REQUIRE(lines[0].contains("metrics"));
  const int objects_start = lines[0]["metrics"]["objects_start"];
  const auto s = Json(dir + "/summary.json");
  CHECK(s["crashed"] == 1);
  CHECK(s["objects"] == objects_start);
  CHECK(s["removed"] == 0);  // whatever it had removed before it died: an unfinished episode removes nothing
  CHECK(s["counted_from_batch"] == 0);
  CHECK(s["cleared"] == 0);
}

TEST_CASE("batch: one process and four shards give the same per-seed results and re-runs add nothing") {
  const std::string one = Tmp("batch_one"), sharded = Tmp("batch_sharded");
  Clean(one);
  Clean(sharded);
  const CliRun r = Declutter(std::string("batch --count 4 --seed 40 ") + kTiny + " --out " + one);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::string dirs;
  for (int i = 0; i < 4; ++i) {
    const std::string d = sharded + "/shard_" + std::to_string(i);
    const CliRun s =
        Declutter(std::string("batch --count 4 --seed 40 ") + kTiny + " --shard " + std::to_string(i) + "/4 --out " + d);
    INFO(s.output);
    REQUIRE(s.exit_code == 0);
    dirs += " " + d;
  }
  const CliRun m = Declutter("merge" + dirs + " --out " + sharded + "/merged");
  INFO(m.output);
  REQUIRE(m.exit_code == 0);
  const auto a = BySeed(one + "/results.jsonl"), b = BySeed(sharded + "/merged/results.jsonl");
  REQUIRE(a.size() == 4);
  CHECK(a == b);
  auto strip = [](nlohmann::json j) {
    for (const char* k : {"wall_time_s", "wall_time_per_action_s", "stage_time_s", "missing_seeds"}) j.erase(k);
    return j;
  };
  CHECK(strip(Json(one + "/summary.json")) == strip(Json(sharded + "/merged/summary.json")));
  CHECK(m.output.find("95% intervals") != std::string::npos);

  // The same command again: everything is finished, nothing runs, no line is added.
  const CliRun again = Declutter(std::string("batch --count 4 --seed 40 ") + kTiny + " --out " + one);
  INFO(again.output);
  CHECK(again.exit_code == 0);
  CHECK(again.output.find("4 episode(s) already finished") != std::string::npos);
  CHECK(Lines(one + "/results.jsonl").size() == 4);

  // Other options into the same directory: refused, naming the difference.
  const CliRun other = Declutter(std::string("batch --count 4 --seed 40 ") + kTiny + " --push off --out " + one);
  CHECK(other.exit_code == 2);
  CHECK(other.output.find("--push") != std::string::npos);
  CHECK(Lines(one + "/results.jsonl").size() == 4);

  // merge: a seed twice is refused; so are shards of different configurations.
  const CliRun dup = Declutter("merge " + one + " " + sharded + "/shard_1");
  CHECK(dup.exit_code == 2);
  CHECK(dup.output.find("duplicate seeds") != std::string::npos);
  CHECK(dup.output.find("seed 41") != std::string::npos);
  const std::string other_config = Tmp("batch_other_config");
  Clean(other_config);
  const CliRun oc = Declutter(std::string("batch --count 4 --seed 40 ") + kTiny + " --push off --shard 1/4 --out " +
                              other_config);
  REQUIRE(oc.exit_code == 0);
  const CliRun mixed = Declutter("merge " + sharded + "/shard_0 " + other_config);
  CHECK(mixed.exit_code == 2);
  CHECK(mixed.output.find("different configurations") != std::string::npos);
  CHECK(mixed.output.find("--push") != std::string::npos);

  // A shard missing from the merge leaves nothing missing (each directory is complete), but a shard
  // whose episodes were never run is reported.
  const std::string lost = Tmp("batch_lost");
  Clean(lost);
  REQUIRE(Declutter(std::string("batch --count 8 --seed 40 ") + kTiny + " --shard 3/4 --episode-timeout 0.001 --out " + lost)
              .exit_code == 1);
  REQUIRE(std::system(("rm '" + lost + "/results.jsonl' && rm -r '" + lost + "/episodes/seed_47'").c_str()) == 0);
  const CliRun missing = Declutter("merge " + lost);
  CHECK(missing.exit_code == 7);
  CHECK(missing.output.find("seeds 43 (interrupted), 47 (not started)") != std::string::npos);

  SECTION("merge --compare pairs the arms by seed and names seeds of one arm only") {
    const std::string grasp_only = Tmp("batch_grasp_only");
    Clean(grasp_only);
    REQUIRE(Declutter(std::string("batch --count 5 --seed 40 ") + kTiny + " --push off --out " + grasp_only).exit_code == 0);
    const CliRun c = Declutter("merge --compare " + one + " " + grasp_only);
    INFO(c.output);
    CHECK(c.exit_code == 0);
    CHECK(c.output.find("paired seeds: 4") != std::string::npos);
    CHECK(c.output.find("only in B (left out): seeds 44") != std::string::npos);
    CHECK(c.output.find("/run/--push: (absent) | \"off\"") != std::string::npos);
    CHECK(c.output.find("objects removed per scene") != std::string::npos);
    CHECK(c.output.find("what the intervals support") != std::string::npos);
    // Differences B - A of per-seed counts, from the two results files.
    const auto b2 = BySeed(grasp_only + "/results.jsonl");
    double diff = 0;
    for (const auto& [seed, line] : a) diff += b2.at(seed)["metrics"]["removed"].get<double>() - line["metrics"]["removed"].get<double>();
    char expected[64];
    std::snprintf(expected, sizeof expected, "%+9.3f", diff / 4);
    CHECK(c.output.find(expected) != std::string::npos);
  }
}
