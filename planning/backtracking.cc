#include "planning/backtracking.h"

#include <algorithm>
#include <set>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/paths.h"

namespace declutter::planning {

const char* ToString(BacktrackingOutcome o) {
  switch (o) {
    case BacktrackingOutcome::kFeasible: return "feasible";
    case BacktrackingOutcome::kNoPlan: return "no plan";
    case BacktrackingOutcome::kBoundReached: return "bound reached";
  }
  return "?";
}

std::string TableClearingDomainPddl() { return ReadTextFile(DataPath("planning/domains/table_clearing.pddl")); }

BacktrackingResult PlanWithBacktracking(const TableClearingProblem& problem, const std::string& domain_pddl, pddl::Planner* planner,
                                        const FeasibilityOracle& oracle, const pddl::SearchLimits& limits) {
  DECLUTTER_THROW_UNLESS(planner != nullptr);
  BacktrackingResult r;
  r.problem = problem;
  // Each rejection forbids one of the 5 x objects ground actions for good, so there are at most
  // 5 x objects rejections and one more planning call.
  const int max_calls = 5 * std::max<int>(1, static_cast<int>(problem.objects.size())) + 1;
  std::set<GroundAtom> facts(problem.init.begin(), problem.init.end());
  for (; r.iterations < max_calls;) {
    pddl::PlanningInput in;
    in.domain_text = domain_pddl;
    in.domain_file = "table_clearing.pddl";
    in.problem_text = WriteProblemPddl(r.problem);
    in.problem_file = r.problem.name + ".pddl";
    const pddl::PlanResult pr = planner->Solve(in, limits);
    ++r.iterations;
    r.planner_status = pr.status;
    r.planner_message = pr.message;
    if (pr.status != pddl::PlanStatus::kSolved) {
      r.plan.clear();
      r.outcome = BacktrackingOutcome::kNoPlan;
      return r;
    }
    r.plan = pr.steps;
    r.cost = pr.cost;
    if (r.plan.empty()) {
      r.outcome = BacktrackingOutcome::kFeasible;
      return r;
    }
    const pddl::PlanStep& first = r.plan.front();
    const Feasibility f = oracle(first);
    if (f.feasible) {
      r.outcome = BacktrackingOutcome::kFeasible;
      return r;
    }
    r.rejected.push_back({first, f.reason});
    DECLUTTER_THROW_UNLESS(!first.args.empty(), first.Text());
    const std::string& o = first.args[0];
    DECLUTTER_THROW_UNLESS(std::count(problem.objects.begin(), problem.objects.end(), o) == 1, o);
    GroundAtom fact;
    if (first.action == "grasp") {
      fact = {"ik_unfeasible_grasp", {o}};
    } else {
      DECLUTTER_THROW_UNLESS(first.action == "push" && first.args.size() == 2, first.Text());
      fact = {"ik_unfeasible_dir", {o, first.args[1]}};
    }
    if (facts.insert(fact).second) r.problem.init.push_back(fact);
    // All five actions of o infeasible (rejected here, or ruled out by the state itself: o cannot
    // be grasped at all, a push would leave the table): drop it from the goal.
    int infeasible = facts.count({"ik_unfeasible_grasp", {o}}) || facts.count({"block_grasp", {o, o}}) ? 1 : 0;
    for (const auto& d : DirectionNames())
      infeasible += facts.count({"ik_unfeasible_dir", {o, d}}) || facts.count({"block_dir", {o, o, d}}) ? 1 : 0;
    auto& goal = r.problem.goal_removed;
    if (infeasible == 1 + static_cast<int>(DirectionNames().size()) && std::count(goal.begin(), goal.end(), o)) {
      goal.erase(std::remove(goal.begin(), goal.end(), o), goal.end());
      r.dropped_objects.push_back(o);
    }
  }
  r.outcome = BacktrackingOutcome::kBoundReached;
  return r;
}

}  // namespace declutter::planning
