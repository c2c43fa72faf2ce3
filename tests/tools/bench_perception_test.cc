// `declutter bench perception --failures` end to end: the failure listing and its flush-stack count.

#include <catch2/catch.hpp>

#include "tests/tools/declutter_cli.h"

#include <regex>
#include <sstream>
#include <string>

using declutter::testing::Declutter;
using Run = declutter::testing::CliRun;

TEST_CASE("declutter bench perception --failures lists misses and counts flush stacks", "[tools][bench]") {
  // Seed 0's first three scenes: scene 2 (10 objects) holds a box on a box of its width (o6 on o1).
  const Run run = Declutter("bench perception --count 3 --objects 3..10 --seed 0 --failures");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const std::regex summary(R"(unmatched objects in flush stacks\s+(\d+) of (\d+) \((\d+) objects in flush stacks\))");
  std::smatch m;
  REQUIRE(std::regex_search(run.output, m, summary));
  const int unmatched_flush = std::stoi(m[1]), unmatched = std::stoi(m[2]), in_flush = std::stoi(m[3]);
  CHECK(in_flush >= 2);  // the upper and the lower object of scene 2's stack
  CHECK(unmatched_flush <= unmatched);
  CHECK(unmatched_flush <= in_flush);
  // The accuracy line agrees with the listing: one "  oK ..." line per unmatched object.
  const std::regex accuracy(R"(objects matched with IoU >= 0.7\s+[\d.]+% \((\d+)/(\d+)\))");
  REQUIRE(std::regex_search(run.output, m, accuracy));
  const int matched = std::stoi(m[1]), total = std::stoi(m[2]);
  CHECK(total - matched == unmatched);
  int listed = 0, headers = 0;
  std::istringstream lines(run.output);
  for (std::string line; std::getline(lines, line);) {
    listed += std::regex_search(line, std::regex(R"(^  o\d+ (box|cylinder) )"));
    if (std::regex_search(line, std::regex(R"(^scene \d+: )"))) {
      ++headers;
      CHECK(std::regex_search(line, std::regex(R"(\(scene generate --objects \d+ --seed \d+; perceive --seed \d+\))")));
    }
  }
  CHECK(listed == unmatched);
  CHECK(headers <= 3);
}
