#pragma once
/// @file
/// Heuristic search on the ground task: A* (optimal with an admissible heuristic), greedy best-first
/// search, an anytime mode, and an exhaustive uniform-cost search kept deliberately simple as the
/// reference the tests compare A* with. States are packed bit vectors with duplicate detection in an
/// open-addressing hash table; search never touches strings (house rule 5).

#include <cstddef>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "pddl/heuristic.h"
#include "pddl/grounder.h"

namespace declutter {
class JsonReader;
}

namespace declutter::pddl {

/// Outcome of a planning call (house rule 3: expected outcomes are values, not exceptions).
enum class PlanStatus {
  kSolved,        ///< a plan was found (see PlanResult::proven_optimal)
  kUnsolvable,    ///< proven: no plan exists (or, for an external incomplete search, none was found)
  kTimeout,       ///< the time limit ran out before a plan was found
  kOutOfMemory,   ///< the memory limit ran out before a plan was found
  kInvalidInput,  ///< the PDDL was malformed or unsupported by the planner
  kUnsupported,   ///< the planner refused the task or the configuration (Fast Downward exit 34)
  kUnavailable,   ///< the planner program is not installed (Fast Downward)
  kFailed,        ///< the planner failed otherwise (crash, unexpected exit code)
};

/// "solved", "unsolvable", "timeout", "out of memory", "invalid input", "unsupported", "unavailable",
/// "failed".
const char* ToString(PlanStatus status);

/// The fields of SearchLimits (common/config_fields.h).
#define DECLUTTER_SEARCH_LIMITS_FIELDS(FIELD)                                                                          \
  FIELD(double, time_limit_s, 60.0, Positive(), "wall-clock limit of the whole call")                                  \
  FIELD(std::size_t, memory_limit_mb, 2048, Positive(), "limit on the search's own data structures (MiB)")             \
  /* A count, not a time, so that the plan does not depend on the machine's load. */                                   \
  FIELD(double, improve_evaluations_x, 4.0, NonNegative(),                                                             \
        "gbfs: evaluations of the improvement phase after the first plan, x the first search's (0: first plan only)")

/// Limits of one planning call (house rule 7).
struct SearchLimits {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_SEARCH_LIMITS_FIELDS)
};

/// The search algorithms of the built-in planner.
enum class SearchAlgorithm {
  kAstar,        ///< A* with LM-cut: optimal
  kAstarHmax,    ///< A* with h^max: optimal, weaker heuristic
  /// The default satisficing search: greedy best-first search with h^FF for a first plan (+ action
  /// elimination), then restarting weighted A* (as kAnytime) within SearchLimits::improve_evaluations_x.
  kGbfs,
  kWeightedAstar,  ///< weighted A* with h^FF, f = g + 2 h (+ action elimination): satisficing, cost-aware
  kAnytime,      ///< GBFS, then weighted A* (w = 3, 2, 1.5, 1) bounded by the best cost: ends optimal
  kUniformCost,  ///< exhaustive uniform-cost (Dijkstra) search without heuristic: optimal, slow
};

/// Name of an algorithm ("astar", "astar-hmax", "gbfs", "wastar", "anytime", "ucs").
const char* ToString(SearchAlgorithm algorithm);

/// A plan: the ground operators in order and their total cost (minimal data).
struct Plan {
  std::vector<OperatorId> operators;
  long long cost = 0;
};

/// Counters of one search.
struct SearchStatistics {
  long long expansions = 0;   ///< states expanded
  long long evaluations = 0;  ///< heuristic evaluations
  long long generated = 0;    ///< successor states generated
  std::size_t peak_memory_bytes = 0;  ///< peak size of the search's data structures
  int initial_h = 0;          ///< heuristic value of the initial state
  double search_time_s = 0;   ///< wall-clock time of the search
};

/// Result of a search.
struct SearchResult {
  PlanStatus status = PlanStatus::kFailed;
  Plan plan;
  bool proven_optimal = false;  ///< the plan's cost is proven optimal
  SearchStatistics stats;
  /// Anytime: the cost of every improving plan and when it was found (s since the start).
  std::vector<std::pair<double, long long>> improvements;
};

/// Runs `algorithm` on `task` within `limits`. Never throws for expected outcomes.
SearchResult Search(const GroundTask& task, SearchAlgorithm algorithm, const SearchLimits& limits);

/// Greedy action elimination (Nakhost & Müller, "Action elimination and plan neighborhood graph
/// search", ICAPS 2010): drops a step together with every later step that thereby becomes inapplicable,
/// whenever the rest still reaches the goal at a lower cost (or the same cost in fewer steps). `plan`
/// must be valid for `task`; the result is valid and never costs more. The satisficing searches apply it.
Plan EliminateActions(const GroundTask& task, const Plan& plan);

/// The packed initial state of `task`.
std::vector<StateWord> InitialState(const GroundTask& task);
/// True if `op` is applicable in packed state `s`.
bool Applicable(const GroundOperator& op, const StateWord* s);
/// Applies `op` to packed state `s` in place (effect conditions read the old state).
void Apply(const GroundOperator& op, std::vector<StateWord>* s);
/// True if packed state `s` satisfies the goal of `task`.
bool IsGoal(const GroundTask& task, const StateWord* s);

}  // namespace declutter::pddl
