#pragma once
// Running the built `declutter` binary from end-to-end tests.

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace declutter::testing {

/// Exit code and combined stdout + stderr of one `declutter` call.
struct CliRun {
  int exit_code = -1;
  std::string output;
};

/// Runs `declutter ARGS` (ARGS as one shell-quoted string) from the build directory.
inline CliRun Declutter(const std::string& args) {
  const std::string cmd = std::string(DECLUTTER_BINARY_DIR) + "/declutter " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// The whole text of a file ("" if it cannot be read).
inline std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// A scratch path in the build directory.
inline std::string Tmp(const std::string& name) { return std::string(DECLUTTER_BINARY_DIR) + "/test_tmp_" + name; }

}  // namespace declutter::testing
