#pragma once
/// @file
/// FastDownwardPlanner: runs Fast Downward (https://www.fast-downward.org) as an external program on
/// the same PDDL, in its own temporary directory, with a time limit, and reads its plan back.
///
/// The program is found, in this order, as the explicit path given, the environment variable
/// DECLUTTER_FAST_DOWNWARD, or `fast-downward.py` (then `fast-downward`) on PATH. Fast Downward is not
/// packaged for Debian; where it is missing, Solve() returns PlanStatus::kUnavailable saying so.
///
/// Modes: optimal = `--search astar(lmcut())` on an encoding with the quantifiers expanded (objects as
/// constants, WriteExpandedPddl), because Fast Downward turns quantified negative preconditions into
/// axioms that LM-cut refuses (exit 34); satisficing = `--alias lama-first`; anytime =
/// `--alias seq-sat-lama-2011` (the best of its sas_plan.N files is read).

#include <string>
#include <utility>
#include <vector>

#include "pddl/plan.h"
#include "pddl/planner.h"

namespace declutter {
class JsonReader;
}

namespace declutter::pddl {

/// How Fast Downward is asked to plan.
enum class FastDownwardMode { kOptimal, kSatisficing, kAnytime };

/// Configuration of FastDownwardPlanner (house rule 7).
struct FastDownwardConfig {
  std::string program;  ///< path of fast-downward.py; empty: DECLUTTER_FAST_DOWNWARD, then PATH
  FastDownwardMode mode = FastDownwardMode::kOptimal;  ///< search configuration
  double kill_grace_s = 5.0;  ///< extra wall time after the limit before the process group is killed (s)
};

/// Reads FastDownwardConfig: "program" (string), "mode" ("optimal" | "satisficing" | "anytime"),
/// "kill_grace_s" (>= 0); unknown keys rejected.
FastDownwardConfig LoadFastDownwardConfig(const JsonReader& json);

/// The Fast Downward program to run: `explicit_path` if non-empty (it must exist), else
/// $DECLUTTER_FAST_DOWNWARD, else fast-downward.py / fast-downward on PATH; "" if none is found.
std::string FindFastDownward(const std::string& explicit_path);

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
  /// Runs Fast Downward; kUnavailable (with a message saying how to install or point to it) if not found.
  PlanResult Solve(const PlanningInput& input, const SearchLimits& limits) override;

 private:
  FastDownwardConfig config_;
};

}  // namespace declutter::pddl
