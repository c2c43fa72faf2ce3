// `declutter predicates` end to end: the binary, its files and its exit codes.

#include <catch2/catch.hpp>

#include "common/paths.h"
#include "tests/tools/declutter_cli.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

using declutter::testing::Declutter;
using Run = declutter::testing::CliRun;

using declutter::testing::Slurp;

std::string Tmp(const std::string& name) { return std::string(DECLUTTER_BINARY_DIR) + "/test_tmp_" + name; }
std::string Scene(const std::string& name) { return declutter::DataPath("scenes/" + name); }

}  // namespace

TEST_CASE("predicates --ground-truth prints facts with reasons and writes the listing, PDDL and top view",
          "[tools][predicates]") {
  const std::string out = Tmp("predicates_stack");
  std::filesystem::remove_all(out);
  const Run r = Declutter("predicates " + Scene("stack.json") + " --ground-truth --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("(on o1 o0)    ; projection overlap") != std::string::npos);
  CHECK(r.output.find("(block_grasp o1 o0)    ; open gripper") != std::string::npos);
  CHECK(Slurp(out + "/facts.txt").find("(on o1 o0)") != std::string::npos);
  const std::string pddl = Slurp(out + "/problem.pddl");
  CHECK(pddl.find("(:domain table_clearing)") != std::string::npos);
  CHECK(pddl.find("(on o1 o0)") != std::string::npos);
  CHECK(std::filesystem::file_size(out + "/top_view.png") > 1000);
  // Deterministic: the same scene gives the same listing.
  const Run again = Declutter("predicates " + Scene("stack.json") + " --ground-truth --out " + out);
  CHECK(again.output == r.output);
}

TEST_CASE("predicates: bad input gives exit code 2 and names the problem", "[tools][predicates]") {
  const Run no_out = Declutter("predicates " + Scene("stack.json") + " --ground-truth");
  CHECK(no_out.exit_code == 2);
  CHECK(no_out.output.find("out") != std::string::npos);
  const Run missing = Declutter("predicates /nonexistent/scene.json --ground-truth --out " + Tmp("predicates_x"));
  CHECK(missing.exit_code == 2);
  CHECK(missing.output.find("/nonexistent/scene.json") != std::string::npos);
  const std::string config = Tmp("predicates_bad_config.json");
  std::ofstream(config) << R"({"grasp_clearance_m": -1})";
  const Run bad = Declutter("predicates " + Scene("stack.json") + " --ground-truth --out " + Tmp("predicates_x") +
                            " --config " + config);
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("grasp_clearance_m") != std::string::npos);
  const Run help = Declutter("predicates --help");
  CHECK(help.exit_code == 0);
  CHECK(help.output.find("usage: declutter predicates") != std::string::npos);
}
