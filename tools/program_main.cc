// The entry point of each of declutter's programs (build/libexec/declutter-<domain>): the
// subcommands linked into it register themselves (tools/cli.h); `build/declutter` (tools/main.cc)
// runs the program that holds the command it is given. `PROGRAM --commands` lists what it holds
// ("command NAME\tSUMMARY", "bench NAME\tSUMMARY"), which the tests compare with the dispatcher's table.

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
  std::printf("usage: declutter <command> [options]    (declutter --help lists every command)\ncommands here:\n");
  for (const auto& [name, cmd] : Commands()) std::printf("  %-12s %s\n", name.c_str(), cmd.summary.c_str());
}

void PrintRegistry() {
  for (const auto& [name, cmd] : Commands())
    if (name != "bench") std::printf("command %s\t%s\n", name.c_str(), cmd.summary.c_str());
  for (const auto& [name, b] : Benches()) std::printf("bench %s\t%s\n", name.c_str(), b.summary.c_str());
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

const bool kBenchRegistered = RegisterCommand({"bench", "run a benchmark", "", &RunBench});

int Main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    PrintTopHelp();
    return args.empty() ? static_cast<int>(ExitCode::kBadInput) : 0;
  }
  if (args[0] == "--commands") {
    PrintRegistry();
    return 0;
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
