// `declutter scene generate|check` end to end: the binary, its files and its exit codes.

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

struct Run {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

Run Declutter(const std::string& args) {
  const std::string cmd = std::string(DECLUTTER_BINARY_DIR) + "/declutter " + args + " 2>&1";
  Run r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string Tmp(const std::string& name) { return std::string(DECLUTTER_BINARY_DIR) + "/test_tmp_" + name; }

}  // namespace

TEST_CASE("scene generate twice gives identical files; check summarises them", "[tools][scene]") {
  const std::string a = Tmp("scene_a.json"), b = Tmp("scene_b.json");
  const Run ra = Declutter("scene generate --objects 8 --seed 1 -o " + a);
  const Run rb = Declutter("scene generate --objects 8 --seed 1 -o " + b);
  INFO(ra.output);
  REQUIRE(ra.exit_code == 0);
  REQUIRE(rb.exit_code == 0);
  CHECK(Slurp(a) == Slurp(b));
  CHECK_FALSE(Slurp(a).empty());
  const Run check = Declutter("scene check " + a);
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
  const Run r = Declutter("scene check " + bad);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("$.objects[0].size_m[2]: must be > 0") != std::string::npos);
  std::remove(bad.c_str());
  const Run range = Declutter("scene generate --objects 21 --seed 1 -o " + Tmp("never.json"));
  CHECK(range.exit_code == 2);
  CHECK(range.output.find("--objects") != std::string::npos);
  const Run missing = Declutter("scene generate --objects 3");
  CHECK(missing.exit_code == 2);
  CHECK(missing.output.find("--output") != std::string::npos);
  const Run help = Declutter("scene --help");
  CHECK(help.exit_code == 0);
  CHECK(help.output.find("usage: declutter scene generate") != std::string::npos);
}
