// The error contract (README "Exit codes"): every command's exit codes for bad input and for its
// failure modes, end to end through the built binary.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <string>

#include "common/json_reader.h"
#include "common/paths.h"
#include "tests/tools/declutter_cli.h"

using namespace declutter;
using declutter::testing::Declutter;
using declutter::testing::Slurp;
using declutter::testing::Tmp;

namespace {

std::string Scene(const std::string& name) { return DataPath("scenes/" + name); }

// An executor config whose segmentation sees no valid depth: the Kinect looks at the table from
// over a metre away, and every depth beyond 0.5 m is dropped. The scene files are fine: the frame is not.
std::string BlindConfig() {
  const std::string path = Tmp("exit_codes_blind.json");
  WriteTextFile(path, R"({"segmentation": {"min_range_m": 0.3, "max_range_m": 0.5}})");
  return path;
}

}  // namespace

TEST_CASE("README's exit-code table lists every code the CLI's help names", "[tools][exit]") {
  const std::string readme = Slurp(DataPath("README.md"));
  const auto at = readme.find("## Exit codes");
  REQUIRE(at != std::string::npos);
  const std::string table = readme.substr(at, readme.find("\n## ", at + 1) - at);
  std::set<int> codes;
  const std::regex row(R"(\n\| ([0-9]+) \| )");
  for (auto it = std::sregex_iterator(table.begin(), table.end(), row); it != std::sregex_iterator(); ++it)
    codes.insert(std::stoi((*it)[1]));
  CHECK(codes == std::set<int>{0, 1, 2, 3, 4, 5, 6, 7, 8});
  const auto help = Declutter("--help");
  CHECK(help.exit_code == 0);
  for (const char* text : {"1 internal error", "2 bad input", "3 no plan", "4 time or step budget", "5 backend failure",
                           "6 optional tool", "7 mismatch", "8 perception failed"})
    CHECK(help.output.find(text) != std::string::npos);
}

TEST_CASE("declutter run: action budget 4, perception failure 8, each recorded as such", "[tools][exit]") {
  const std::string budget = Tmp("exit_run_budget");
  std::system(("rm -rf " + budget).c_str());
  // Three separated objects, one action allowed: the budget runs out with objects left.
  auto r = Declutter("run --scene " + DataPath("scenes/regression/separated.json") +
                     " --perception ground-truth --max-actions 1 --out " + budget);
  INFO(r.output);
  CHECK(r.exit_code == 4);
  nlohmann::json record = LoadJsonFile(budget + "/episode.json");
  CHECK(record.at("outcome") == "action_budget");
  CHECK(record.at("metrics").at("actions") == 1);

  const std::string blind = Tmp("exit_run_blind");
  std::system(("rm -rf " + blind).c_str());
  r = Declutter("run --scene " + Scene("isolated_box.json") + " --config " + BlindConfig() + " --out " + blind);
  INFO(r.output);
  CHECK(r.exit_code == 8);
  record = LoadJsonFile(blind + "/episode.json");
  CHECK(record.at("outcome") == "perception_failed");
  REQUIRE(record.at("steps").size() == 1);
  CHECK(record.at("steps")[0].at("perception").at("status") == "no_valid_depth");
}

TEST_CASE("declutter predicates and perceive: perception failure 8, bad input 2", "[tools][exit]") {
  const std::string seg = Tmp("exit_seg_blind.json");
  WriteTextFile(seg, R"({"min_range_m": 0.3, "max_range_m": 0.5})");
  auto r = Declutter("predicates " + Scene("isolated_box.json") + " --seg-config " + seg + " --out " + Tmp("exit_pred"));
  INFO(r.output);
  CHECK(r.exit_code == 8);
  CHECK(r.output.find("perception failed: no_valid_depth") != std::string::npos);
  CHECK(Declutter("predicates /nonexistent.json --out " + Tmp("exit_pred")).exit_code == 2);

  const std::string out = Tmp("exit_perceive");
  r = Declutter("perceive " + Scene("isolated_box.json") + " --config " + seg + " --out " + out);
  INFO(r.output);
  CHECK(r.exit_code == 8);
  CHECK(LoadJsonFile(out + "/report.json").at("segmentation").at("status") == "no_valid_depth");  // still written
  r = Declutter("perceive " + Scene("isolated_box.json") + " --out " + out);
  CHECK(r.exit_code == 0);
  CHECK(Declutter("perceive " + Scene("isolated_box.json")).exit_code == 2);  // --out missing
  WriteTextFile(Tmp("exit_bad_seg.json"), R"({"max_range": 2})");
  r = Declutter("perceive " + Scene("isolated_box.json") + " --config " + Tmp("exit_bad_seg.json") + " --out " + out);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("max_range") != std::string::npos);
}

TEST_CASE("every command exits 2 on bad input and names it", "[tools][exit]") {
  struct Case {
    std::string args, named;
  };
  const std::string garbage = Tmp("exit_garbage.json");
  WriteTextFile(garbage, "{\"objects\": [");
  const std::string garbage_episode = Tmp("exit_report_garbage");
  std::filesystem::create_directories(garbage_episode);
  WriteTextFile(garbage_episode + "/episode.json", "{\"steps\": [");
  const std::vector<Case> cases = {
      {"frobnicate", "frobnicate"},
      {"run --random 0", "--random"},
      {"replay /nonexistent/episode.json", "/nonexistent/episode.json"},
      {"replay " + garbage, garbage},
      {"batch --count 0 --out " + Tmp("exit_batch"), "--count"},
      {"merge /nonexistent_batch", "/nonexistent_batch"},
      {"perceive " + garbage + " --out " + Tmp("exit_p"), garbage},
      {"predicates " + garbage + " --ground-truth --out " + Tmp("exit_p"), garbage},
      {"render " + garbage + " --out " + Tmp("exit_r"), garbage},
      {"scene check " + garbage, garbage},
      {"scene generate --objects 0 --seed 1 -o " + Tmp("exit_s.json"), "--objects"},
      {"plan /nonexistent/domain.pddl /nonexistent/p.pddl", "/nonexistent/domain.pddl"},
      {"validate /nonexistent/domain.pddl p.pddl plan", "/nonexistent/domain.pddl"},
      {"info --bogus", "--bogus"},
      {"bench nosuch", "nosuch"},
      {"bench planner --sizes x", "--sizes"},
      {"sim-bridge --scene " + garbage, garbage},
      {"report /nonexistent_report_dir", "/nonexistent_report_dir"},
      {"report " + garbage_episode, garbage_episode + "/episode.json"},
      {"report --bogus", "--bogus"},
  };
  for (const auto& c : cases) {
    const auto r = Declutter(c.args);
    INFO("declutter " << c.args << "\n" << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.named) != std::string::npos);
  }
  // A malformed record is named once, with its line and column.
  auto r = Declutter("report " + garbage_episode);
  INFO(r.output);
  CHECK(r.output.find(garbage_episode + "/episode.json:1:") != std::string::npos);
  int times = 0;
  for (std::size_t at = r.output.find(garbage_episode); at != std::string::npos; at = r.output.find(garbage_episode, at + 1)) ++times;
  CHECK(times == 1);
}
