#pragma once
/// @file
/// FastDownwardPlanner: runs Fast Downward (https://www.fast-downward.org) as an external program on
/// the same PDDL, in its own temporary directory, with a time limit, and reads its plan back.
///
/// The program is found, in this order, as the explicit path given, the environment variable
/// DECLUTTER_FAST_DOWNWARD, or `fast-downward.py` (then `fast-downward`) on PATH. Fast Downward is not
/// packaged for Debian; where it is missing, Solve() returns PlanStatus::kUnavailable saying so.
///
/// The driver's contract used here (fast-downward.py, driver/arguments.py and returncodes.py):
///   fast-downward.py --plan-file sas_plan --overall-time-limit Ns --overall-memory-limit NM
///                    [--alias A] domain.pddl problem.pddl [--search CONFIG]
/// run in a fresh temporary directory; the plan is read from `sas_plan` (an anytime configuration
/// writes `sas_plan.1`, `sas_plan.2`, ..., each cheaper than the last); `fast-downward.py --version`
/// prints the version; the exit code says what happened (FastDownwardExitCodeName).
///
/// Configurations (declutter's --search -> Fast Downward):
///   astar   -> `--search astar(lmcut())` (the driver's alias seq-opt-lmcut), optimal, on an encoding
///              with the quantifiers expanded (objects as constants, WriteExpandedPddl): Fast Downward
///              turns quantified negative preconditions into axioms, which LM-cut refuses (exit 34);
///   gbfs    -> `--alias lama-first` (lazy greedy search, h^FF + landmarks) on the lifted domain;
///   anytime -> `--alias seq-sat-lama-2011` on the lifted domain (the best of its sas_plan.N files is
///              read, also when the time limit stops it: exit 23 with plans written).

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config_fields.h"
#include "pddl/plan.h"
#include "pddl/planner.h"

namespace declutter {
class JsonReader;
}

namespace declutter::pddl {

/// How Fast Downward is asked to plan.
enum class FastDownwardMode { kOptimal, kSatisficing, kAnytime };
/// The modes' names in configs.
inline const EnumNames<FastDownwardMode>& ConfigEnumNames(FastDownwardMode) {
  static const EnumNames<FastDownwardMode> k = {{FastDownwardMode::kOptimal, "optimal"},
                                                {FastDownwardMode::kSatisficing, "satisficing"},
                                                {FastDownwardMode::kAnytime, "anytime"}};
  return k;
}

/// The fields of FastDownwardConfig (common/config_fields.h).
#define DECLUTTER_FAST_DOWNWARD_CONFIG_FIELDS(FIELD)                                                                   \
  FIELD(std::string, program, "", Any(), "path of fast-downward.py; empty: DECLUTTER_FAST_DOWNWARD, then PATH")        \
  FIELD(FastDownwardMode, mode, FastDownwardMode::kOptimal, Any(), "search configuration")                             \
  FIELD(double, kill_grace_s, 5.0, InRange(0, 3600), "extra wall time after the limit before the process group is killed")

/// Configuration of FastDownwardPlanner (house rule 7).
struct FastDownwardConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_FAST_DOWNWARD_CONFIG_FIELDS)
};

/// The Fast Downward program to run: `explicit_path` if non-empty (it must exist), else
/// $DECLUTTER_FAST_DOWNWARD, else fast-downward.py / fast-downward on PATH; "" if none is found.
std::string FindFastDownward(const std::string& explicit_path);

/// What `program --version` prints (its first line, trimmed), run once per program and cached;
/// "unknown (...)" when the program does not answer --version with exit 0 within 10 s.
std::string FastDownwardVersion(const std::string& program);

/// The driver arguments declutter passes for `mode` (after --plan-file and the limits, before the
/// input files) and after the input files: e.g. {"--alias", "lama-first"} and {}.
std::pair<std::vector<std::string>, std::vector<std::string>> FastDownwardConfiguration(FastDownwardMode mode);

/// Our outcome for a Fast Downward exit code (driver/returncodes.py): 0-3 solved (1-3: plan found, then
/// out of memory/time); 10, 11 unsolvable (proven); 12 unsolvable (incomplete search found none);
/// 20, 22 out of memory; 21, 23, 24 timeout; 31, 33, 36 invalid input; 34, 37 unsupported; else failed.
PlanStatus MapFastDownwardExitCode(int code);
/// Fast Downward's name for an exit code, e.g. "SEARCH_UNSUPPORTED" ("unknown exit code N" otherwise).
std::string FastDownwardExitCodeName(int code);

/// The cheapest plan among Fast Downward plan files given as (file name, text): `sas_plan` or the
/// `sas_plan.N` of an anytime run. Throws BadInput for a malformed file; empty input -> no steps, no cost.
ParsedPlan BestFastDownwardPlan(const std::vector<std::pair<std::string, std::string>>& files);

/// Fast Downward as a Planner.
class FastDownwardPlanner : public Planner {
 public:
  explicit FastDownwardPlanner(FastDownwardConfig config) : config_(std::move(config)) {}
  std::string Name() const override;
  bool Optimal() const override { return config_.mode == FastDownwardMode::kOptimal; }
  /// {"backend": "fast-downward", "name", "search", "program", "version", "configuration" (the
  /// arguments), "encoding" ("expanded" without axioms, or "lifted"), "encoding_note"}; "program"
  /// is "" and "version" "not found" where Fast Downward is missing.
  nlohmann::json Describe() const override;
  /// Runs Fast Downward; kUnavailable (with a message saying how to install or point to it) if not found.
  PlanResult Solve(const PlanningInput& input, const SearchLimits& limits) override;

 private:
  FastDownwardConfig config_;
};

}  // namespace declutter::pddl
