// A batch as a Slurm job array on a real one-node cluster (tools/slurm/local-cluster.sh): the merged
// results equal a local `--jobs 2` run of the same seeds; a task cancelled mid-episode leaves its
// episodes reported missing, and resubmitting it completes them without duplicate lines.
// CTest label "slurm"; skipped (exit 77) where the Slurm or munge packages are missing.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "common/paths.h"
#include "tests/tools/declutter_cli.h"

namespace {

using declutter::testing::Declutter;
using declutter::testing::Slurp;
using declutter::testing::Tmp;

struct Shell {
  int code = -1;
  std::string out;
};

Shell Sh(const std::string& cmd) {
  Shell r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  REQUIRE(p);
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string Script(const std::string& name) { return declutter::DataPath("tools/slurm/" + name); }

// Brings the local cluster up in a folder of its own and takes it down again (also when a check fails).
class LocalCluster {
 public:
  LocalCluster() : env_("DECLUTTER_SLURM_DIR=/tmp/declutter-slurm-test-" + std::to_string(getpid()) + " ") {
    const Shell s = Sh(env_ + Script("local-cluster.sh") + " start");
    INFO(s.out);
    REQUIRE(s.code == 0);
    const auto at = s.out.find("export SLURM_CONF=");
    REQUIRE(at != std::string::npos);
    std::string conf = s.out.substr(at + 18);
    conf = conf.substr(0, conf.find('\n'));
    setenv("SLURM_CONF", conf.c_str(), 1);
  }
  ~LocalCluster() { Sh(env_ + Script("local-cluster.sh") + " stop"); }

 private:
  std::string env_;
};

void SkipWithoutSlurm() {
  const Shell s = Sh("for e in sbatch squeue scancel; do command -v $e > /dev/null || exit 1; done; "
                     "for e in slurmctld slurmd munged; do command -v $e > /dev/null || test -x /usr/sbin/$e || exit 1; done");
  if (s.code != 0) {
    std::printf("SKIPPED: the Slurm packages are missing (Debian 12: slurm-wlm munge; bash tools/setup.sh installs them)\n");
    std::fflush(stdout);
    std::_Exit(77);
  }
}

// Waits (bounded) until the cluster has no job left.
void WaitForAllJobs(int limit_s) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const Shell q = Sh("squeue -h -o %i");
    REQUIRE(q.code == 0);
    if (q.out.find_first_not_of(" \n") == std::string::npos) return;
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO("jobs still queued after " << waited << " s:\n" << q.out << Sh("squeue").out);
    REQUIRE(waited < limit_s);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

std::map<std::string, std::string> Submission(const std::string& out) {
  std::map<std::string, std::string> ids;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos && (line.rfind("array_job=", 0) == 0 || line.rfind("merge_job=", 0) == 0))
      ids[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return ids;
}

// Per seed, each results line without its timing fields and its directory.
std::map<std::uint64_t, nlohmann::json> Results(const std::string& path) {
  std::map<std::uint64_t, nlohmann::json> by_seed;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("dir");
    j.erase("process_wall_time_s");
    if (j.contains("metrics")) {
      j["metrics"].erase("wall_time_s");
      j["metrics"].erase("stage_time_s");
    }
    const std::uint64_t seed = j["seed"];
    INFO(path << ": seed " << seed << " twice");
    REQUIRE(by_seed.count(seed) == 0);
    by_seed[seed] = j;
  }
  return by_seed;
}

nlohmann::json SummaryWithoutTiming(const std::string& path) {
  nlohmann::json j = nlohmann::json::parse(Slurp(path));
  for (const char* key : {"wall_time_s", "wall_time_per_action_s", "stage_time_s", "missing_seeds"}) j.erase(key);
  return j;
}

const char* kEpisodes = "--count 8 --objects 1..3 --seed 500 --perception ground-truth --episode-timeout 300";

}  // namespace

TEST_CASE("a 4-task Slurm array gives the results of a local --jobs 2 run, and a cancelled task completes on resubmission") {
  SkipWithoutSlurm();
  const std::string local = Tmp("slurm_local"), array = Tmp("slurm_array");
  Sh("rm -rf '" + local + "' '" + array + "'");
  const auto l = Declutter(std::string("batch ") + kEpisodes + " --jobs 2 --out " + local);
  INFO(l.output);
  REQUIRE(l.exit_code == 0);
  const auto expected = Results(local + "/results.jsonl");
  REQUIRE(expected.size() == 8);

  LocalCluster cluster;
  const std::string submit = Script("submit.sh") + " --declutter " + DECLUTTER_BINARY_DIR + "/declutter";
  {
    // The whole array, then the dependent merge.
    const Shell s = Sh(submit + " --tasks 4 --out " + array + " -- " + kEpisodes);
    INFO(s.out);
    REQUIRE(s.code == 0);
    REQUIRE(Submission(s.out).size() == 2);
    WaitForAllJobs(600);
    const auto merged = Results(array + "/merged/results.jsonl");
    REQUIRE(merged.size() == 8);
    for (const auto& [seed, line] : expected) {
      INFO("seed " << seed);
      REQUIRE(merged.count(seed) == 1);
      CHECK(merged.at(seed) == line);
    }
    CHECK(SummaryWithoutTiming(array + "/merged/summary.json") == SummaryWithoutTiming(local + "/summary.json"));
    for (int task = 0; task < 4; ++task) CHECK(Results(array + "/shard_" + std::to_string(task) + "/results.jsonl").size() == 2);
  }

  SECTION("scancel of one task mid-episode: its episodes are reported missing; a resubmission completes them") {
    const std::string cancelled = Tmp("slurm_cancelled");
    Sh("rm -rf '" + cancelled + "'");
    const Shell s = Sh(submit + " --tasks 4 --out " + cancelled + " -- " + kEpisodes);
    INFO(s.out);
    REQUIRE(s.code == 0);
    const auto ids = Submission(s.out);
    REQUIRE(ids.count("array_job") == 1);
    // Task 2 (seeds 502 and 506): cancel it while its first episode runs (a directory without a line).
    const std::string shard = cancelled + "/shard_2";
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      const bool running = Sh("test -d '" + shard + "/episodes/seed_502' && ! grep -q '\"seed\":502' '" + shard +
                              "/results.jsonl' 2> /dev/null").code == 0;
      if (running) break;
      REQUIRE(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 300);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    REQUIRE(Sh("scancel " + ids.at("array_job") + "_2").code == 0);
    WaitForAllJobs(600);
    const std::string merge_log = Sh("cat '" + cancelled + "'/slurm/merge_*.out").out;
    INFO(merge_log);
    CHECK(merge_log.find("missing: " + shard) != std::string::npos);
    CHECK(merge_log.find("(exit 7)") != std::string::npos);
    const nlohmann::json partial = nlohmann::json::parse(Slurp(cancelled + "/merged/summary.json"));
    REQUIRE(!partial["missing_seeds"].empty());
    for (const auto& seed : partial["missing_seeds"]) CHECK((seed == 502 || seed == 506));
    // The episode killed mid-way is in the summary as interrupted, with its objects not removed.
    CHECK(partial["episodes_per_outcome"].value("interrupted", 0) >= 1);

    const Shell again = Sh(submit + " --tasks 4 --array 2 --out " + cancelled + " -- " + kEpisodes);
    INFO(again.out);
    REQUIRE(again.code == 0);
    WaitForAllJobs(600);
    const auto shard_lines = Results(shard + "/results.jsonl");  // fails on a duplicate seed
    CHECK(shard_lines.size() == 2);
    CHECK(Sh("test -d '" + shard + "/episodes/seed_502.prev_1'").code == 0);  // the interrupted attempt kept
    const auto merged = Results(cancelled + "/merged/results.jsonl");
    REQUIRE(merged.size() == 8);
    for (const auto& [seed, line] : expected) {
      INFO("seed " << seed);
      CHECK(merged.at(seed) == line);
    }
    const nlohmann::json complete = nlohmann::json::parse(Slurp(cancelled + "/merged/summary.json"));
    CHECK(complete["missing_seeds"].empty());
    CHECK(complete["episodes"] == 8);
    CHECK(SummaryWithoutTiming(cancelled + "/merged/summary.json") == SummaryWithoutTiming(local + "/summary.json"));
  }
}
