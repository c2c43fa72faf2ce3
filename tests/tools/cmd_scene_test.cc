// `declutter scene generate|check` end to end: the binary, its files and its exit codes.

#include <catch2/catch.hpp>

#include "tests/tools/declutter_cli.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

using declutter::testing::Declutter;
using declutter::testing::Slurp;
using declutter::testing::Tmp;

TEST_CASE("scene generate twice gives identical files - check summarises them", "[tools][scene]") {
  const std::string a = Tmp("scene_a.json"), b = Tmp("scene_b.json");
  const declutter::testing::CliRun ra = Declutter("scene generate --objects 8 --seed 1 -o " + a);
  const declutter::testing::CliRun rb = Declutter("scene generate --objects 8 --seed 1 -o " + b);
  INFO(ra.output);
  REQUIRE(ra.exit_code == 0);
  REQUIRE(rb.exit_code == 0);
  CHECK(Slurp(a) == Slurp(b));
  CHECK_FALSE(Slurp(a).empty());
  const declutter::testing::CliRun check = Declutter("scene check " + a);
  INFO(check.output);
  CHECK(check.exit_code == 0);
  CHECK(check.output.find("8 object(s)") != std::string::npos);
  CHECK(check.output.find("rests on") != std::string::npos);
  CHECK(check.output.find("nearest (gap)") != std::string::npos);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST_CASE("scene check names the bad field and exits 2", "[tools][scene]") {
  const std::string bad = Tmp("scene_bad.json");
  std::ofstream(bad) << R"({"objects": [{"id": 0, "shape": "box", "size_m": [0.05, 0.05, -0.05], "position_m": [0.5, 0, 0.03]}]})";
  const declutter::testing::CliRun r = Declutter("scene check " + bad);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("$.objects[0].size_m[2]: must be > 0") != std::string::npos);
  std::remove(bad.c_str());
  const declutter::testing::CliRun range = Declutter("scene generate --objects 21 --seed 1 -o " + Tmp("never.json"));
  CHECK(range.exit_code == 2);
  CHECK(range.output.find("--objects") != std::string::npos);
  const declutter::testing::CliRun missing = Declutter("scene generate --objects 3");
  CHECK(missing.exit_code == 2);
  CHECK(missing.output.find("--output") != std::string::npos);
  const declutter::testing::CliRun help = Declutter("scene --help");
  CHECK(help.exit_code == 0);
  CHECK(help.output.find("usage: declutter scene generate") != std::string::npos);
}
