// Faults in long batches (README "Faults in long batches"): an episode's process killed with
// SIGKILL in the middle of its episode, an episode that hangs, a full disk under the output folder,
// and unreadable scene files among good ones (batch --scenes). The batch records each as what it is,
// goes on with the next episode, and loses nothing already recorded. Every wait is bounded.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/json_reader.h"
#include "common/paths.h"
#include "tests/tools/declutter_cli.h"

using namespace declutter;
using declutter::testing::Slurp;
using declutter::testing::Tmp;

namespace {

// Runs a bash script; returns its exit status.
int Bash(const std::string& name, const std::string& script) {
  const std::string path = Tmp(name + ".sh");
  WriteTextFile(path, "set -u\n" + script);
  const int status = std::system(("bash " + path).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<nlohmann::json> Results(const std::string& dir) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(Slurp(dir + "/results.jsonl"));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(ParseJson(line, dir + "/results.jsonl"));
  return lines;
}

std::map<std::uint64_t, nlohmann::json> BySeed(const std::vector<nlohmann::json>& lines) {
  std::map<std::uint64_t, nlohmann::json> m;
  for (const auto& l : lines) m[l.at("seed").get<std::uint64_t>()] = l;
  return m;
}

// Shell helpers: the batch in the background, waiting (bounded) for a file or a process, the
// process of one episode (found by its own output folder, which no other process names).
const char* kHelpers = R"sh(
declutter() { "$BIN/declutter" "$@"; }
wait_for_file() { for _ in $(seq 1 "$2"); do [ -s "$1" ] && return 0; sleep 0.1; done; return 1; }
wait_for_text() { for _ in $(seq 1 "$3"); do grep -qF -- "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done; return 1; }
episode_pid() { pgrep -f -- "--out $1( |\$)" | head -n 1; }
wait_for_pid() { for _ in $(seq 1 "$2"); do p=$(episode_pid "$1"); [ -n "$p" ] && { echo "$p"; return 0; }; sleep 0.1; done; return 1; }
wait_gone() { for _ in $(seq 1 "$2"); do kill -0 "$1" 2>/dev/null || return 0; sleep 0.1; done; kill -9 "$1"; return 1; }
)sh";

}  // namespace

TEST_CASE("batch: an episode killed with SIGKILL mid-episode is recorded as crashed, its record kept, the batch goes on",
          "[tools][batch][faults]") {
  const std::string dir = Tmp("batch_kill9");
  const int rc = Bash("batch_kill9", std::string("BIN=") + DECLUTTER_BINARY_DIR + "\nD=" + dir + "\n" + kHelpers + R"sh(
rm -rf "$D"
declutter batch --count 2 --objects 3..3 --seed 21 --jobs 1 --perception ground-truth --out "$D" > "$D.log" 2>&1 &
batch=$!
# Episode seed 21: once its first executed step is in its record on disk (the record is written
# before the first step too, with no steps), it is in the middle of its episode: kill -9.
wait_for_text "$D/episodes/seed_21/episode.json" '"execution_s"' 3000 || { echo "no step in the record of seed 21"; exit 10; }
pid=$(episode_pid "$D/episodes/seed_21") || true
[ -n "$pid" ] || { echo "seed 21 already finished"; exit 11; }
kill -9 "$pid"
wait_gone "$batch" 6000 || { echo "batch did not finish"; exit 12; }
wait "$batch"; echo "batch exit $?" >> "$D.log"
)sh");
  INFO(Slurp(dir + ".log"));
  REQUIRE(rc == 0);
  const auto results = BySeed(Results(dir));
  REQUIRE(results.size() == 2);  // the batch went on with the next episode
  const nlohmann::json& killed = results.at(21);
  CHECK(killed.at("outcome") == "crashed");
  CHECK(killed.at("signal") == 9);
  // What the killed episode had recorded stays readable.
  const nlohmann::json record = LoadJsonFile(dir + "/episodes/seed_21/episode.json");
  CHECK(!record.at("steps").empty());
  CHECK(killed.at("metrics").at("objects_start") == 3);
  CHECK(results.at(22).at("outcome") != "crashed");
  CHECK(results.at(22).contains("exit_code"));
}

TEST_CASE("batch: an episode that hangs is killed at --episode-timeout and recorded as killed_timeout",
          "[tools][batch][faults]") {
  const std::string dir = Tmp("batch_hang");
  const int rc = Bash("batch_hang", std::string("BIN=") + DECLUTTER_BINARY_DIR + "\nD=" + dir + "\n" + kHelpers + R"sh(
rm -rf "$D"
declutter batch --count 2 --objects 1..1 --seed 31 --jobs 1 --episode-timeout 15 --perception ground-truth --out "$D" > "$D.log" 2>&1 &
batch=$!
# Episode seed 31 hangs: its process is stopped (no progress, no exit) as soon as it runs.
pid=$(wait_for_pid "$D/episodes/seed_31" 3000) || { echo "seed 31 never started"; exit 10; }
kill -STOP "$pid"
wait_gone "$batch" 6000 || { echo "batch did not finish"; exit 12; }
)sh");
  INFO(Slurp(dir + ".log"));
  REQUIRE(rc == 0);
  const auto results = BySeed(Results(dir));
  REQUIRE(results.size() == 2);
  CHECK(results.at(31).at("outcome") == "killed_timeout");
  CHECK(results.at(31).at("process_wall_time_s").get<double>() >= 15.0);
  CHECK(results.at(32).at("outcome") != "killed_timeout");
}

TEST_CASE("batch: a full disk under the output folder gives write_error episodes, each recorded, none corrupted",
          "[tools][batch][faults]") {
  // A real full disk: a 384 KiB tmpfs mounted in a private mount namespace of this test (it
  // vanishes with the namespace; the results are copied out first). Needs root or user namespaces.
  std::string unshare = "unshare -m";
  if (std::system("unshare -m true > /dev/null 2>&1") != 0) {
    unshare = "unshare -r -m";
    if (std::system("unshare -r -m true > /dev/null 2>&1") != 0) {
      WARN("unshare -m is not permitted here: the full-disk case is not run");
      return;
    }
  }
  const std::string dir = Tmp("batch_full_disk");
  const int rc = Bash("batch_full_disk", std::string("BIN=") + DECLUTTER_BINARY_DIR + "\nD=" + dir + "\nUNSHARE='" +
                                             unshare + "'\n" + kHelpers + R"sh(
rm -rf "$D" && mkdir -p "$D/mnt"
$UNSHARE bash -c '
  mount -t tmpfs -o size=384k tmpfs "$1/mnt" || exit 20
  timeout 600 "$2/declutter" batch --count 3 --objects 2..2 --seed 41 --jobs 1 --images --perception ground-truth \
      --out "$1/mnt/b" > "$1/batch.log" 2>&1
  echo "batch exit $?" >> "$1/batch.log"
  df -k "$1/mnt" >> "$1/batch.log"
  cp -r "$1/mnt/b" "$1/copy"
' _ "$D" "$BIN"
)sh");
  INFO(Slurp(dir + "/batch.log"));
  REQUIRE(rc == 0);
  // The disk holds one episode with its images (about 280 KiB), not three: it fills up during the
  // second. Every episode has its line (the batch went on after each failure), each as what it was.
  const auto results = BySeed(Results(dir + "/copy"));
  REQUIRE(results.size() == 3);
  int write_errors = 0;
  for (const auto& [seed, line] : results) {
    INFO("seed " << seed << ": " << line.dump());
    const std::string record_path = dir + "/copy/episodes/seed_" + std::to_string(seed) + "/episode.json";
    if (line.at("outcome") != "write_error") {
      // Finished before the disk filled: its record is complete and says the same.
      CHECK(line.at("exit_code") != 1);
      CHECK(LoadJsonFile(record_path).at("outcome") == line.at("outcome"));
      continue;
    }
    ++write_errors;
    CHECK(line.at("exit_code") == 1);
    CHECK(line.value("error", std::string()).find("No space left on device") != std::string::npos);
    // A record written before the disk filled up is complete JSON, never a torn file.
    if (std::filesystem::exists(record_path)) CHECK_NOTHROW(LoadJsonFile(record_path));
  }
  CHECK(write_errors >= 1);
  CHECK(results.at(43).at("outcome") == "write_error");  // the disk was full by the last episode
}

TEST_CASE("batch --scenes: scene files the loader refuses, among good ones, are recorded as bad_input and the batch "
          "goes on",
          "[tools][batch][faults]") {
  // Four scene files: two good ones, one that is not JSON and one whose object has no size. The
  // good ones run (ground-truth perception: quick); the bad ones get their lines without a process.
  const std::string scenes = Tmp("batch_scenes_in");
  std::filesystem::remove_all(scenes);
  std::filesystem::create_directories(scenes);
  std::filesystem::copy_file(DataPath("scenes/isolated_box.json"), scenes + "/a_isolated_box.json");
  WriteTextFile(scenes + "/b_not_json.json", "{\"objects\": [\n");
  nlohmann::json bad = LoadJsonFile(DataPath("scenes/isolated_box.json"));
  bad["objects"][0].erase("size_m");
  WriteTextFile(scenes + "/c_no_size.json", bad.dump(2));
  std::filesystem::copy_file(DataPath("scenes/stack.json"), scenes + "/d_stack.json");
  WriteTextFile(scenes + "/d_stack.expect.json", "{}");  // a regression golden: not a scene
  const std::string out = Tmp("batch_scenes_out");
  std::filesystem::remove_all(out);
  const testing::CliRun run = testing::Declutter("batch --scenes " + scenes + " --seed 7 --jobs 2 --perception "
                                                 "ground-truth --out " + out);
  INFO(run.output);
  CHECK(run.exit_code == 2);  // only bad input kept episodes from finishing
  const auto results = BySeed(Results(out));
  REQUIRE(results.size() == 4);
  CHECK(results.at(7).at("scene").get<std::string>().find("a_isolated_box.json") != std::string::npos);
  CHECK(results.at(7).at("outcome") == "cleared");
  CHECK(results.at(10).at("scene").get<std::string>().find("d_stack.json") != std::string::npos);
  CHECK(results.at(10).contains("metrics"));
  for (const std::uint64_t seed : {8, 9}) {
    INFO("seed " << seed << ": " << results.at(seed).dump());
    CHECK(results.at(seed).at("outcome") == "bad_input");
    CHECK_THAT(results.at(seed).value("error", ""), Catch::Contains(seed == 8 ? "b_not_json.json" : "c_no_size.json"));
  }
  CHECK_THAT(results.at(9).value("error", ""), Catch::Contains("size_m"));
  CHECK_THAT(run.output, Catch::Contains("bad_input"));
  // Running it again adds nothing: the bad-input lines are kept, not re-run.
  const testing::CliRun again = testing::Declutter("batch --scenes " + scenes + " --seed 7 --jobs 2 --perception "
                                                   "ground-truth --out " + out);
  CHECK(again.exit_code == 2);
  CHECK(Results(out).size() == 4);
  // An episode interrupted with its batch (its record written, no results line): counted with its
  // scene's objects, which the batch of scene files knows from the record only.
  std::string kept;
  for (const nlohmann::json& line : Results(out))
    if (line.at("seed") != 10) kept += line.dump() + "\n";
  WriteTextFile(out + "/results.jsonl", kept);
  REQUIRE(testing::Declutter("merge " + out + " --out " + out + "_merged").exit_code != 2);
  const auto merged = BySeed(Results(out + "_merged"));
  REQUIRE(merged.count(10));
  CHECK(merged.at(10).at("outcome") == "interrupted");
  CHECK(merged.at(10).at("objects") == LoadJsonFile(DataPath("scenes/stack.json")).at("objects").size());
  // --objects makes random scenes: refused with --scenes; a folder without scenes is refused.
  CHECK(testing::Declutter("batch --scenes " + scenes + " --objects 2..3 --out " + out + "_x").exit_code == 2);
  std::filesystem::create_directories(out + "_empty");
  const testing::CliRun empty = testing::Declutter("batch --scenes " + out + "_empty --out " + out + "_y");
  CHECK(empty.exit_code == 2);
  CHECK_THAT(empty.output, Catch::Contains("no scene files"));
}
