#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/error.h"
#include "common/process.h"

using namespace declutter;

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A fresh scratch directory for one test case.
std::string ScratchDir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("declutter_process_" + name + "_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// ProcessOptions built field by field (C++17 has no designated initialisers).
struct Opts : ProcessOptions {
  Opts& Stdin(const std::string& p) { stdin_path = p; return *this; }
  Opts& Stdout(const std::string& p) { stdout_path = p; return *this; }
  Opts& Stderr(const std::string& p) { stderr_path = p; return *this; }
  Opts& Dir(const std::string& p) { working_dir = p; return *this; }
  Opts& Pipe() { stdin_pipe = true; return *this; }
  Opts& Group() { new_process_group = true; return *this; }
};

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("Process passes argv verbatim, without a shell, and reports exit status", "[common][process]") {
  const std::string dir = ScratchDir("argv");
  const std::string out = dir + "/it's out.txt";  // a quote and a space: just characters
  // printf's format is a literal argument; a shell would have split or expanded these.
  const ProcessStatus s = RunProcess({"printf", "%s|%s", "a'b c", "$HOME *"}, Opts().Stdout(out), 10.0);
  CHECK(s.Succeeded());
  CHECK(s.exit_code == 0);
  CHECK(Slurp(out) == "a'b c|$HOME *");

  const ProcessStatus f = RunProcess({"false"}, {}, 10.0);
  CHECK(f.exited);
  CHECK(f.exit_code == 1);
  CHECK_FALSE(f.Succeeded());
  CHECK(f.Describe() == "exit status 1");
  std::filesystem::remove_all(dir);
}

TEST_CASE("Process redirects stdin from a file and a pipe, stdout and stderr to files", "[common][process]") {
  const std::string dir = ScratchDir("redirect");
  {
    std::ofstream(dir + "/in.txt") << "from a file\n";
  }
  CHECK(RunProcess({"cat"}, Opts().Stdin(dir + "/in.txt").Stdout(dir + "/cat.txt"), 10.0).Succeeded());
  CHECK(Slurp(dir + "/cat.txt") == "from a file\n");

  // A pipe carries more than one pipe buffer (64 KiB) while the child drains it.
  Process cat({"cat"}, Opts().Pipe().Stdout(dir + "/pipe.txt"));
  const std::string block(1 << 20, 'x');
  cat.WriteStdin(block.data(), block.size());
  cat.WriteStdin("end", 3);
  CHECK(cat.Wait(10.0).Succeeded());
  CHECK(Slurp(dir + "/pipe.txt") == block + "end");

  // Both streams into one file, and stderr apart.
  const std::vector<std::string> both = {"sh", "-c", "echo out; echo err >&2"};
  CHECK(RunProcess(both, Opts().Stdout(dir + "/both.txt").Stderr(dir + "/both.txt"), 10.0).Succeeded());
  CHECK(Slurp(dir + "/both.txt") == "out\nerr\n");
  CHECK(RunProcess(both, Opts().Stdout(dir + "/o.txt").Stderr(dir + "/e.txt"), 10.0).Succeeded());
  CHECK(Slurp(dir + "/o.txt") == "out\n");
  CHECK(Slurp(dir + "/e.txt") == "err\n");

  // The working directory; relative redirection paths stay relative to the parent's.
  CHECK(RunProcess({"pwd"}, Opts().Stdout(dir + "/pwd.txt").Dir(dir), 10.0).Succeeded());
  CHECK(std::filesystem::equivalent(Slurp(dir + "/pwd.txt").substr(0, Slurp(dir + "/pwd.txt").size() - 1), dir));
  std::filesystem::remove_all(dir);
}

TEST_CASE("Process time-outs, kills and signals", "[common][process]") {
  const auto t0 = std::chrono::steady_clock::now();
  const ProcessStatus s = RunProcess({"sleep", "30"}, {}, 0.2);
  CHECK(s.timed_out);
  CHECK_FALSE(s.Succeeded());
  CHECK(s.signal == SIGKILL);
  CHECK(SecondsSince(t0) < 5.0);

  Process p({"sleep", "30"});
  CHECK_FALSE(p.Poll().has_value());
  p.Kill(SIGTERM);
  const ProcessStatus t = p.Wait(10.0);
  CHECK_FALSE(t.exited);
  CHECK(t.signal == SIGTERM);
  CHECK_FALSE(t.timed_out);
  CHECK(t.Describe().rfind("killed by signal 15", 0) == 0);
  CHECK(p.finished());

  // A group kill ends the children the program started, too: `wait` would block on the grandchild.
  const auto t1 = std::chrono::steady_clock::now();
  Process g({"sh", "-c", "sleep 30 & wait"}, Opts().Group());
  g.Kill(SIGKILL);
  CHECK(g.Wait(10.0).signal == SIGKILL);
  CHECK(SecondsSince(t1) < 5.0);

  // A handle that goes out of scope kills its child.
  pid_t orphan = -1;
  {
    Process q({"sleep", "30"});
    orphan = q.pid();
  }
  CHECK(::kill(orphan, 0) != 0);
}

TEST_CASE("Process errors name the program or the file", "[common][process]") {
  try {
    Process p({"declutter-no-such-program"});
    FAIL("expected Error");
  } catch (const Error& e) {
    CHECK(std::string(e.what()) == "cannot start 'declutter-no-such-program': not found");
  }
  CHECK_THROWS_AS(Process(std::vector<std::string>{}), Error);
  try {
    Process p({"true"}, Opts().Stdout("/nonexistent-dir/x.txt"));
    FAIL("expected Error");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("'/nonexistent-dir/x.txt'") != std::string::npos);
  }
  // Writing to a child that has exited is an Error, not a SIGPIPE that ends the test.
  Process t({"true"}, Opts().Pipe());
  for (int i = 0; i < 1000 && !t.Poll(); ++i) ::usleep(2000);
  REQUIRE(t.finished());
  const std::string block(1 << 17, 'x');
  CHECK_THROWS_AS(t.WriteStdin(block.data(), block.size()), Error);
  Process none({"true"});
  CHECK_THROWS_AS(none.WriteStdin("x", 1), Error);
  CHECK(none.Wait(10.0).Succeeded());
}

TEST_CASE("FindProgram looks programs up on PATH", "[common][process]") {
  const auto sh = FindProgram("sh");
  REQUIRE(sh.has_value());
  CHECK(sh->find('/') != std::string::npos);
  CHECK(FindProgram(*sh) == sh);
  CHECK_FALSE(FindProgram("declutter-no-such-program").has_value());
  CHECK_FALSE(FindProgram("").has_value());
}
