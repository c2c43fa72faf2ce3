// build/declutter is a thin dispatcher over the per-domain programs in build/libexec/ (issue 16):
// its table must route every command and bench area to the program that registers it, with the
// same summary, and every command's --help must work through it.

#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <sstream>
#include <string>

#include "tests/tools/declutter_cli.h"

using declutter::testing::CliRun;
using declutter::testing::Declutter;

namespace {

CliRun Run(const std::string& cmd) {
  CliRun r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  REQUIRE(p);
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// "  name   summary" lines of a help text after `header`, up to the next blank line.
std::map<std::string, std::string> Listed(const std::string& help, const std::string& header) {
  std::map<std::string, std::string> out;
  const std::size_t from = help.find(header);
  REQUIRE(from != std::string::npos);
  std::istringstream in(help.substr(from + header.size()));
  std::string line;
  while (std::getline(in, line) && !line.empty()) {
    const std::size_t b = line.find_first_not_of(' ');
    const std::size_t e = line.find(' ', b);
    out[line.substr(b, e - b)] = line.substr(line.find_first_not_of(' ', e));
  }
  return out;
}

}  // namespace

TEST_CASE("the dispatcher routes every command and bench area to the program that holds it", "[tools][cli]") {
  const std::map<std::string, std::string> commands = Listed(Declutter("--help").output, "commands:\n");
  const std::map<std::string, std::string> benches = Listed(Declutter("bench --help").output, "areas:\n");
  std::set<std::string> seen_commands = {"bench"}, seen_benches;
  for (const char* program : {"plan", "scene", "core", "ros"}) {
    const std::string path = std::string(DECLUTTER_BINARY_DIR) + "/libexec/declutter-" + program;
    const CliRun reg = Run(path + " --commands");
    REQUIRE(reg.exit_code == 0);
    std::istringstream in(reg.output);
    std::string kind, rest;
    while (in >> kind && std::getline(in, rest)) {
      const std::string name = rest.substr(1, rest.find('\t') - 1), summary = rest.substr(rest.find('\t') + 1);
      INFO(program << ": " << kind << " " << name);
      const bool bench = kind == "bench";
      if (!bench && (name == "run" || name == "replay" || name == "perceive" || name == "predicates") &&
          std::string(program) == "ros") {
        // declutter-ros holds cmd_run.cc for `run --backend ros` and cmd_perceive.cc / cmd_predicates.cc for
        // `--bag`; everything else runs in declutter-core.
        if (name == "run") CHECK(Declutter("--which run --backend ros").output == path + "\n");
        if (name == "perceive" || name == "predicates")
          CHECK(Declutter("--which " + name + " --bag x.bag --out d").output == path + "\n");
        continue;
      }
      const auto& table = bench ? benches : commands;
      REQUIRE(table.count(name) == 1);
      CHECK(table.at(name) == summary);
      CHECK(Declutter(std::string("--which ") + (bench ? "bench " : "") + name).output == path + "\n");
      CHECK(Declutter((bench ? "bench " : "") + name + " --help").exit_code == 0);
      (bench ? seen_benches : seen_commands).insert(name);
    }
  }
  for (const auto& [name, summary] : commands) CHECK(seen_commands.count(name) == 1);
  for (const auto& [name, summary] : benches) CHECK(seen_benches.count(name) == 1);
  CHECK(Declutter("no-such-command").exit_code == 2);
  CHECK(Declutter("bench no-such-area").exit_code == 2);
  CHECK(Declutter("--version").output.rfind("declutter ", 0) == 0);
}

TEST_CASE("planning and scene commands load neither PCL, VTK, OSMesa nor ROS", "[tools][cli]") {
  for (const char* program : {"plan", "scene"}) {
    const CliRun l = Run("env LD_TRACE_LOADED_OBJECTS=1 " + std::string(DECLUTTER_BINARY_DIR) + "/libexec/declutter-" + program);
    INFO(program << ":\n" << l.output);
    CHECK(l.output.find("libvtk") == std::string::npos);
    CHECK(l.output.find("libOSMesa") == std::string::npos);
    CHECK(l.output.find("libroscpp") == std::string::npos);
    CHECK(l.output.find("libpcl_") == std::string::npos);
  }
  const CliRun plan = Run("env LD_TRACE_LOADED_OBJECTS=1 " + std::string(DECLUTTER_BINARY_DIR) + "/libexec/declutter-plan");
  CHECK(plan.output.find("libmujoco") == std::string::npos);
  const CliRun core = Run("env LD_TRACE_LOADED_OBJECTS=1 " + std::string(DECLUTTER_BINARY_DIR) + "/libexec/declutter-core");
  INFO(core.output);
  CHECK(core.output.find("libvtk") == std::string::npos);
  CHECK(core.output.find("libroscpp") == std::string::npos);
}
