#pragma once
/// @file
/// The declutter CLI's plumbing: exit codes, option parsing, and self-registering subcommands and
/// benchmarks. A subcommand lives in its own tools/cmd_<name>.cc and registers itself:
///
///     static const bool kRegistered = declutter::tools::RegisterCommand({
///         "render", "render a scene's synthetic Kinect frame", kHelpText, &RunRender});
///
/// A benchmark area lives in tools/bench_<area>.cc and registers with RegisterBench.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace declutter::tools {

/// Exit codes of the CLI: a documented, tested contract (README "Exit codes").
enum class ExitCode : int {
  kOk = 0,               ///< success (for `run`: the table was cleared)
  kInternalError = 1,    ///< a bug or an unexpected library failure
  kBadInput = 2,         ///< bad CLI arguments, files, configs, scenes or PDDL
  kNoPlan = 3,           ///< the planner proved that no plan exists / the episode stopped with objects left
  kTimeout = 4,          ///< a time or step budget ran out (`run`: wall time, simulated time, action budget)
  kBackendFailure = 5,   ///< the robot/simulator backend failed (physics blow-up, lost connection)
  kUnavailable = 6,      ///< an optional external tool (Fast Downward, ffmpeg, ROS) is not installed
  kMismatch = 7,         ///< a check found a difference (`validate`: invalid plan; `replay`: diverged)
  kPerceptionFailed = 8, ///< the depth frame could not be used (no table in view, no valid depth, a malformed
                         ///< frame from the sensor): the input files were fine, the sensor's data was not
};

/// Declares one option of a command: `--name VALUE` (takes_value) or a flag `--name`.
struct OptionSpec {
  std::string name;        ///< without the leading dashes
  bool takes_value = true;
};

/// Parsed arguments of one (sub)command: options by name, plus positional arguments in order.
/// Unknown options and missing values throw BadInput naming the option and the command.
class Args {
 public:
  Args(const std::vector<std::string>& tokens, const std::vector<OptionSpec>& spec, const std::string& command);

  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  std::string Str(const std::string& name, const std::string& fallback) const;
  /// Required string option; throws BadInput if absent.
  std::string RequiredStr(const std::string& name) const;
  double Double(const std::string& name, double fallback) const;
  std::int64_t Int(const std::string& name, std::int64_t fallback) const;
  /// Integer in [lo, hi]; throws BadInput naming the option otherwise.
  std::int64_t IntInRange(const std::string& name, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const;
  std::uint64_t Seed(const std::string& name, std::uint64_t fallback) const;
  /// An inclusive integer range written `A..B` (or a single `N`).
  std::pair<std::int64_t, std::int64_t> Range(const std::string& name, std::pair<std::int64_t, std::int64_t> fallback) const;
  /// One of `choices`; throws BadInput listing them otherwise.
  std::string Choice(const std::string& name, const std::string& fallback, const std::vector<std::string>& choices) const;
  const std::vector<std::string>& positional() const { return positional_; }
  /// Demands exactly `n` positional arguments, described by `what` in the error.
  void RequirePositional(std::size_t n, const std::string& what) const;

 private:
  [[noreturn]] void Fail(const std::string& message) const;
  std::string command_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

/// A subcommand: `declutter <name> ...`.
struct Command {
  std::string name;     ///< the first word after `declutter`
  std::string summary;  ///< one line for `declutter --help`
  std::string help;     ///< full help text (usage, options with defaults, examples)
  std::function<int(const std::vector<std::string>& args)> run;  ///< returns an ExitCode value
};

/// A benchmark area: `declutter bench <name> ...`.
struct Bench {
  std::string name;
  std::string summary;
  std::string help;
  std::function<int(const std::vector<std::string>& args)> run;
};

/// Registers a subcommand (call from a static initialiser); returns true.
bool RegisterCommand(Command command);
/// Registers a benchmark area; returns true.
bool RegisterBench(Bench bench);
/// All registered subcommands, by name.
const std::map<std::string, Command>& Commands();
/// All registered benchmark areas, by name.
const std::map<std::string, Bench>& Benches();

/// Removes ROS remapping arguments (`name:=value`: `__name:=other`, `/joint_states:=/wam/joint_states`,
/// `__log:=...` as roslaunch passes them) from `tokens` and returns them, for the commands that run a
/// ROS node (sim-bridge, run --backend ros). Throws BadInput for one with an empty side.
std::vector<std::string> TakeRosArguments(std::vector<std::string>* tokens);

/// True if `args` asks for help (`--help` or `-h`).
bool WantsHelp(const std::vector<std::string>& args);

/// Prints a progress line `label [#####     ] done/total  ETA 12 s` to stderr (overwriting the line
/// when stderr is a terminal, one line per call otherwise).
void PrintProgress(const std::string& label, std::size_t done, std::size_t total, double elapsed_s);

}  // namespace declutter::tools
