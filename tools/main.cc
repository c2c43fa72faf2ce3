// declutter: the command-line entry point. Subcommands register themselves (tools/cli.h).

#include <sys/personality.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/paths.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

void PrintTopHelp() {
  std::printf(
      "declutter — a testbed for robots that clear cluttered tables by pushing and grasping\n"
      "(a Barrett WAM with a two-finger gripper, a Kinect looking down, MuJoCo physics).\n\n"
      "usage: declutter <command> [options]    (declutter <command> --help for details)\n\n"
      "commands:\n");
  for (const auto& [name, cmd] : Commands()) std::printf("  %-12s %s\n", name.c_str(), cmd.summary.c_str());
  std::printf(
      "\nexit codes: 0 ok, 1 internal error, 2 bad input, 3 no plan / not cleared, 4 time or step budget,\n"
      "            5 backend failure, 6 optional tool unavailable, 7 mismatch (validate, replay),\n"
      "            8 perception failed (no table in view, unusable depth frame)\n"
      "data files are read from %s (override with DECLUTTER_DATA_DIR)\n",
      DataRoot().c_str());
}

int RunBench(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::printf("usage: declutter bench <area> [options]    (declutter bench <area> --help for details)\n\n"
                "Benchmarks print a table with the median, the spread and the reference target.\nareas:\n");
    for (const auto& [name, b] : Benches()) std::printf("  %-12s %s\n", name.c_str(), b.summary.c_str());
    return args.empty() ? static_cast<int>(ExitCode::kBadInput) : 0;
  }
  const auto it = Benches().find(args[0]);
  if (it == Benches().end()) throw BadInput("declutter bench: unknown area '" + args[0] + "' (see 'declutter bench --help')");
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (WantsHelp(rest)) {
    std::printf("%s", it->second.help.c_str());
    return 0;
  }
  return it->second.run(rest);
}

const bool kBenchRegistered = RegisterCommand({"bench", "run a benchmark (sim, render, perception, predicates, planner, ik, motion, episodes)",
                                               "", &RunBench});

int Main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    PrintTopHelp();
    return args.empty() ? static_cast<int>(ExitCode::kBadInput) : 0;
  }
  if (args[0] == "--version") {
    std::printf("declutter %s\n", BuildRevision().c_str());
    return 0;
  }
  const auto it = Commands().find(args[0]);
  if (it == Commands().end()) {
    std::fprintf(stderr, "declutter: unknown command '%s' (see 'declutter --help')\n", args[0].c_str());
    return static_cast<int>(ExitCode::kBadInput);
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (it->first != "bench" && WantsHelp(rest) && !it->second.help.empty()) {
    std::printf("%s", it->second.help.c_str());
    return 0;
  }
  return it->second.run(rest);
}

}  // namespace
}  // namespace declutter::tools

int main(int argc, char** argv) {
  using declutter::tools::ExitCode;
  // Determinism (DESIGN.md): PCL's supervoxel/LCCP segmentation orders its work by heap addresses,
  // so with address-space randomisation the same frame can segment differently from one process
  // to the next. Re-executing once without randomisation makes runs with the same inputs repeat on
  // a quiet machine; it does not cover everything (the renderer's worker threads can still shift
  // heap addresses under load), so this is a mitigation, not the fix, which belongs in perception.
  // DECLUTTER_KEEP_ASLR=1 skips it.
  const int persona = personality(0xffffffff);
  if (persona != -1 && !(persona & ADDR_NO_RANDOMIZE) && !std::getenv("DECLUTTER_KEEP_ASLR")) {
    if (personality(static_cast<unsigned long>(persona) | ADDR_NO_RANDOMIZE) != -1) {
      setenv("DECLUTTER_KEEP_ASLR", "1", 1);  // never loop, even where the flag does not stick
      execv("/proc/self/exe", argv);
      // execv failed: carry on with randomisation.
    }
  }
  try {
    return declutter::tools::Main(argc, argv);
  } catch (const declutter::BadInput& e) {
    std::fprintf(stderr, "declutter: error: %s\n", e.what());
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const declutter::OutputError& e) {
    // Disk full, a read-only or vanished output folder: what was written before stays.
    std::fprintf(stderr, "declutter: cannot write output: %s\n", e.what());
    return static_cast<int>(ExitCode::kInternalError);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "declutter: internal error: %s\n", e.what());
    return static_cast<int>(ExitCode::kInternalError);
  }
}
