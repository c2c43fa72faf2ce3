#pragma once
/// @file
/// The planner interface (OMPL / Fast Downward style): one class per algorithm, chosen by name, all
/// solving the same input (domain and problem PDDL text) into the same result type. Implementations:
/// the built-in planners here ("astar", "astar-hmax", "gbfs", "wastar", "anytime", "ucs") and
/// FastDownwardPlanner (pddl/fast_downward.h).

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "pddl/search.h"

namespace declutter::pddl {

/// One plan step as text: action name and argument objects, e.g. {"push", {"o1", "dir2"}}.
struct PlanStep {
  std::string action;
  std::vector<std::string> args;
  /// "(push o1 dir2)".
  std::string Text() const;
  friend bool operator==(const PlanStep& a, const PlanStep& b) { return a.action == b.action && a.args == b.args; }
};

/// The input of a planning call: the texts and the names used for them in error messages.
struct PlanningInput {
  std::string domain_text;
  std::string domain_file = "domain.pddl";
  std::string problem_text;
  std::string problem_file = "problem.pddl";
};

/// The outcome of a planning call.
struct PlanResult {
  PlanStatus status = PlanStatus::kFailed;
  std::vector<PlanStep> steps;  ///< the plan (kSolved)
  long long cost = 0;           ///< its cost (kSolved)
  bool proven_optimal = false;  ///< the cost is proven optimal
  SearchStatistics stats;       ///< built-in planners only
  /// Built-in gbfs and anytime: the cost of the first plan and of every improving one, with the time
  /// it was found (s since the search started).
  std::vector<std::pair<double, long long>> improvements;
  double total_time_s = 0;      ///< the whole call: parsing, grounding, search (or the subprocess)
  std::string message;          ///< for anything but kSolved: what happened (error text, exit code)
};

/// A planner: solves PDDL tasks. Expected outcomes are statuses; bad PDDL gives kInvalidInput with
/// the parser's file:line:column message.
class Planner {
 public:
  virtual ~Planner() = default;
  /// Its name, as accepted by MakePlanner.
  virtual std::string Name() const = 0;
  /// True if a kSolved result is always optimal.
  virtual bool Optimal() const = 0;
  /// What runs, for the episode record: at least {"backend", "name"}; Fast Downward adds its
  /// program, version, configuration and encoding.
  virtual nlohmann::json Describe() const { return {{"backend", "builtin"}, {"name", Name()}, {"optimal", Optimal()}}; }
  /// Solves `input` within `limits`.
  virtual PlanResult Solve(const PlanningInput& input, const SearchLimits& limits) = 0;
};

/// A built-in planner: parses, grounds and runs one SearchAlgorithm.
class BuiltinPlanner : public Planner {
 public:
  explicit BuiltinPlanner(SearchAlgorithm algorithm) : algorithm_(algorithm) {}
  std::string Name() const override { return ToString(algorithm_); }
  bool Optimal() const override {
    return algorithm_ == SearchAlgorithm::kAstar || algorithm_ == SearchAlgorithm::kAstarHmax ||
           algorithm_ == SearchAlgorithm::kUniformCost;
  }
  PlanResult Solve(const PlanningInput& input, const SearchLimits& limits) override;

 private:
  SearchAlgorithm algorithm_;
};

/// A* with LM-cut (optimal).
class AstarPlanner : public BuiltinPlanner {
 public:
  AstarPlanner() : BuiltinPlanner(SearchAlgorithm::kAstar) {}
};
/// Greedy best-first search with h^FF, then a bounded improvement phase (satisficing).
class GbfsPlanner : public BuiltinPlanner {
 public:
  GbfsPlanner() : BuiltinPlanner(SearchAlgorithm::kGbfs) {}
};
/// GBFS, then bounded weighted A* rounds down to w = 1 (anytime; optimal if it finishes).
class AnytimePlanner : public BuiltinPlanner {
 public:
  AnytimePlanner() : BuiltinPlanner(SearchAlgorithm::kAnytime) {}
};
/// Exhaustive uniform-cost search (the reference for tests).
class UniformCostPlanner : public BuiltinPlanner {
 public:
  UniformCostPlanner() : BuiltinPlanner(SearchAlgorithm::kUniformCost) {}
};

/// The built-in planner names MakePlanner accepts.
const std::vector<std::string>& BuiltinPlannerNames();

/// A planner by name: a built-in one ("astar", "astar-hmax", "gbfs", "wastar", "anytime", "ucs"), or
/// "fast-downward-astar", "fast-downward-gbfs", "fast-downward-anytime" (Fast Downward with the
/// program found as FastDownwardPlanner does; `fd_path` overrides). Throws BadInput for other names.
/// PlannerName gives the name for a backend ("builtin" | "fast-downward") and a search
/// ("astar" | "gbfs" | "anytime" | ...), e.g. ("fast-downward", "gbfs") -> "fast-downward-gbfs".
std::unique_ptr<Planner> MakePlanner(const std::string& name, const std::string& fd_path = "");
std::string PlannerName(const std::string& backend, const std::string& search);

/// The steps of `plan` on `task`.
std::vector<PlanStep> PlanSteps(const GroundTask& task, const Plan& plan);

}  // namespace declutter::pddl
