#pragma once
/// @file
/// Plan with lazy geometric backtracking (thesis Algorithm 1): plan, check the first action with a
/// feasibility oracle (the motion layer answers it with IK), and while it is infeasible add the matching
/// `ik_unfeasible_grasp` / `ik_unfeasible_dir` fact and plan again. An object whose five actions (grasp
/// and four pushes) have all been found infeasible, or are ruled out by the state itself (the self-facts
/// `(block_grasp o o)`: not graspable at all; `(block_dir o o d)`: the push leaves the table), is dropped
/// from the goal and reported (thesis rule, docs/facts/thesis-implementation.md §1.4). Bounded: at most 5 x objects rejections (each of the
/// 5 x objects ground actions at most once), hence at most 5 x objects + 1 planning calls.

#include <functional>
#include <string>
#include <vector>

#include "pddl/planner.h"
#include "planning/table_problem.h"

namespace declutter::planning {

/// The oracle's answer for one ground action.
struct Feasibility {
  bool feasible = true;
  std::string reason;  ///< why not (e.g. "no IK solution for the pre-grasp pose")
};

/// Decides whether a ground action (grasp o / push o d) can be executed now.
using FeasibilityOracle = std::function<Feasibility(const pddl::PlanStep& action)>;

/// How the backtracking loop ended.
enum class BacktrackingOutcome {
  kFeasible,      ///< `plan` starts with a feasible action (or is empty: the goal already holds)
  kNoPlan,        ///< the planner found no plan (see `planner_status`)
  kBoundReached,  ///< 5 x objects + 1 planning calls without a feasible first action (a planner that
                  ///< ignores the ik_unfeasible facts)
};

/// "feasible", "no plan", "bound reached".
const char* ToString(BacktrackingOutcome outcome);

/// One rejected first action.
struct RejectedAction {
  pddl::PlanStep action;
  std::string reason;
};

/// Result of PlanWithBacktracking.
struct BacktrackingResult {
  BacktrackingOutcome outcome = BacktrackingOutcome::kNoPlan;
  pddl::PlanStatus planner_status = pddl::PlanStatus::kFailed;  ///< of the last planning call
  std::string planner_message;                      ///< of the last planning call
  std::vector<pddl::PlanStep> plan;                       ///< the last plan (kFeasible: its first step is feasible)
  long long cost = 0;                               ///< its cost
  TableClearingProblem problem;                     ///< the last problem: with ik_unfeasible facts, reduced goal
  std::vector<std::string> dropped_objects;         ///< objects dropped from the goal, in order
  std::vector<RejectedAction> rejected;             ///< every rejected first action, in order
  int iterations = 0;                               ///< planning calls made
};

/// Runs thesis Algorithm 1 on `problem` with `planner` (domain text `domain_pddl`) and `oracle`.
/// Each planning call gets `limits`. Throws BadInput if an object named in the plan is unknown.
BacktrackingResult PlanWithBacktracking(const TableClearingProblem& problem, const std::string& domain_pddl, pddl::Planner* planner,
                                        const FeasibilityOracle& oracle, const pddl::SearchLimits& limits);

/// The table-clearing domain text (planning/domains/table_clearing.pddl under the data root).
std::string TableClearingDomainPddl();

}  // namespace declutter::planning
