// `declutter bench startup`: how long each subcommand takes to start, and what it loads (issue 16).

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/process.h"
#include "common/rng.h"
#include "common/stats.h"
#include "planning/backtracking.h"
#include "planning/table_problem.h"
#include "planning/table_problem_generator.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench startup [--repeat N] [--problems K] [--objects N] [--seed S]\n\n"
    "Runs `build/declutter` as a user does and times each call from spawn to exit (wall clock,\n"
    "median over N runs, default 20): `--version`, `--help`, `CMD --help` for every command, and\n"
    "`plan` end to end on K generated problems of N objects (default 10 problems of 20 objects, the\n"
    "problems of `declutter bench planner --sizes 20 --seed S`, default seed 1), with A* + LM-cut: the\n"
    "plans are optimal (the row says how many were proven so). For each row it also lists the shared\n"
    "libraries the program that serves it loads (the dynamic loader's own list, LD_TRACE_LOADED_OBJECTS)\n"
    "and whether PCL, VTK, MuJoCo, OSMesa or ROS are among them.\n\n"
    "targets: --version <= 30 ms, plan (20 objects) <= 100 ms (median wall)\n";

std::string Self() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw Error("bench startup: cannot find this executable");
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string Dir(const std::string& path) { return path.substr(0, path.rfind('/')); }

/// Runs argv (stdout to `out`, "" = /dev/null; stderr to `err`, likewise), with `env` (NAME=VALUE)
/// added to its environment through env(1); returns the exit code and the wall time in ms.
std::pair<int, double> Spawn(const std::vector<std::string>& argv, const std::string& out = "", const std::string& err = "",
                             const std::vector<std::string>& env = {}) {
  std::vector<std::string> a;
  if (!env.empty()) {
    a.push_back("/usr/bin/env");
    a.insert(a.end(), env.begin(), env.end());
  }
  a.insert(a.end(), argv.begin(), argv.end());
  ProcessOptions options;
  options.stdout_path = out.empty() ? "/dev/null" : out;
  options.stderr_path = err.empty() ? "/dev/null" : err;
  const auto t0 = std::chrono::steady_clock::now();
  const ProcessStatus s = RunProcess(a, options, 600.0);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return {s.exited ? s.exit_code : 128 + s.signal, ms};
}

struct Libraries {
  int count = 0;
  bool pcl = false, vtk = false, mujoco = false, osmesa = false, ros = false;
};

/// The shared libraries `program` loads, as the dynamic loader lists them without running it.
Libraries LoadedBy(const std::string& program, const std::string& scratch) {
  Spawn({program}, scratch, "", {"LD_TRACE_LOADED_OBJECTS=1"});
  Libraries l;
  std::string line;
  const std::string text = ReadTextFile(scratch);
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    start = end == std::string::npos ? text.size() : end + 1;
    if (line.find("linux-vdso") != std::string::npos || line.find_first_not_of(" \t") == std::string::npos) continue;
    ++l.count;
    l.pcl |= line.find("libpcl_") != std::string::npos;
    l.vtk |= line.find("libvtk") != std::string::npos;
    l.mujoco |= line.find("libmujoco") != std::string::npos;
    l.osmesa |= line.find("libOSMesa") != std::string::npos;
    l.ros |= line.find("libroscpp") != std::string::npos;
  }
  return l;
}

int RunBenchStartup(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"repeat"}, {"problems"}, {"objects"}, {"seed"}}, "bench startup");
  args.RequirePositional(0, "no positional arguments");
  const int repeat = static_cast<int>(args.IntInRange("repeat", 20, 1, 10000));
  const int problems = static_cast<int>(args.IntInRange("problems", 10, 1, 1000));
  const int objects = static_cast<int>(args.IntInRange("objects", 20, 1, 200));
  const std::uint64_t seed = args.Seed("seed", 1);
  const std::string declutter = Dir(Dir(Self())) + "/declutter";  // build/libexec/.. = build/
  char tmpl[] = "/tmp/declutter-bench-startup-XXXXXX";
  if (!::mkdtemp(tmpl)) throw Error("bench startup: cannot create a temporary directory");
  const std::string tmp = tmpl;
  const std::string scratch = tmp + "/out.txt";

  // The commands, as `declutter --help` lists them.
  Spawn({declutter, "--help"}, scratch);
  std::vector<std::vector<std::string>> rows = {{"--version"}, {"--help"}};
  {
    const std::string help = ReadTextFile(scratch);
    const std::size_t from = help.find("commands:\n");
    const std::size_t to = help.find("\n\n", from);
    if (from == std::string::npos || to == std::string::npos) throw Error("bench startup: cannot read `declutter --help`");
    std::size_t p = from + 10;
    while (p < to) {
      const std::size_t e = help.find('\n', p);
      const std::string line = help.substr(p, e - p);
      const std::size_t b = line.find_first_not_of(' ');
      if (b != std::string::npos) rows.push_back({line.substr(b, line.find(' ', b) - b), "--help"});
      p = e + 1;
    }
  }
  // The generated problems (those of `bench planner --sizes N --seed S`).
  const std::string domain = tmp + "/table_clearing.pddl";
  WriteTextFile(domain, planning::TableClearingDomainPddl());
  Rng rng(seed * 1000003ull + static_cast<std::uint64_t>(objects));
  std::vector<std::string> problem_files;
  for (int k = 0; k < problems; ++k) {
    problem_files.push_back(tmp + "/random_" + std::to_string(objects) + "_" + std::to_string(k) + ".pddl");
    WriteTextFile(problem_files.back(), planning::WriteProblemPddl(planning::RandomTableClearingProblem(objects, &rng)));
  }

  std::printf("declutter bench startup: %s, median of %d runs per row (wall clock, spawn to exit)\n\n", declutter.c_str(), repeat);
  std::printf("| command | program | shared libs | PCL | VTK | MuJoCo | OSMesa | ROS | median ms | min ms | max ms | target |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  auto yn = [](bool b) { return b ? "yes" : "no"; };
  bool met = true;
  auto print_row = [&](const std::string& label, const std::vector<std::string>& which_args, const std::vector<double>& ms,
                       const char* target, double target_ms) {
    std::string program = declutter;
    if (!which_args.empty() && which_args[0] != "--version" && which_args[0] != "--help") {
      std::vector<std::string> w = {declutter, "--which"};
      w.insert(w.end(), which_args.begin(), which_args.end());
      if (Spawn(w, scratch).first == 0) {
        program = ReadTextFile(scratch);
        while (!program.empty() && program.back() == '\n') program.pop_back();
      }
    }
    const Libraries l = LoadedBy(program, scratch);
    const Summary s = Summarize(ms);
    const bool ok = target_ms <= 0 || s.median <= target_ms;
    met = met && ok;
    std::printf("| %s | %s | %d | %s | %s | %s | %s | %s | %.1f | %.1f | %.1f | %s%s |\n", label.c_str(),
                program.substr(program.rfind('/') + 1).c_str(), l.count, yn(l.pcl), yn(l.vtk), yn(l.mujoco), yn(l.osmesa),
                yn(l.ros), s.median, s.min, s.max, target, target_ms > 0 ? (ok ? " met" : " MISSED") : "");
    std::fflush(stdout);
  };
  for (const auto& row : rows) {
    std::vector<std::string> argv = {declutter};
    argv.insert(argv.end(), row.begin(), row.end());
    std::vector<double> ms;
    for (int i = 0; i < repeat; ++i) ms.push_back(Spawn(argv).second);
    std::string label = "declutter";
    for (const auto& a : row) label += " " + a;
    const bool version = row[0] == "--version";
    print_row(label, row, ms, version ? "<= 30 ms" : "-", version ? 30 : 0);
  }
  // plan end to end: every problem `repeat` times (round robin), the summary line checked for optimality.
  std::vector<double> ms;
  int proven = 0, solved = 0;
  for (int i = 0; i < repeat; ++i) {
    for (const auto& problem : problem_files) {
      const auto [code, t] = Spawn({declutter, "plan", domain, problem}, "", scratch);
      ms.push_back(t);
      if (i == 0) {
        solved += code == 0;
        proven += code == 0 && ReadTextFile(scratch).find("(optimal)") != std::string::npos;
      }
    }
  }
  print_row("declutter plan (" + std::to_string(objects) + " objects, A*; " + std::to_string(proven) + " of " +
                std::to_string(problems) + " plans proven optimal)",
            {"plan"}, ms, "<= 100 ms", 100);
  if (solved != problems) std::printf("note: %d of %d problems unsolved or failed\n", problems - solved, problems);
  std::printf("\ntargets %s\n", met ? "met" : "MISSED");
  for (const auto& f : problem_files) std::remove(f.c_str());
  std::remove(domain.c_str());
  std::remove(scratch.c_str());
  ::rmdir(tmp.c_str());
  return 0;
}

const bool kRegistered = RegisterBench(
    {"startup", "start-up time and loaded libraries of every subcommand (median of N runs)", kHelp, &RunBenchStartup});

}  // namespace
}  // namespace declutter::tools
