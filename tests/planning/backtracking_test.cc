// Thesis Algorithm 1: replanning after infeasible first actions.

#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "common/rng.h"
#include "planning/backtracking.h"
#include "pddl/parser.h"
#include "pddl/plan.h"
#include "pddl/planner.h"
#include "planning/table_problem.h"
#include "planning/table_problem_generator.h"

using namespace declutter;
using namespace declutter::pddl;
using namespace declutter::planning;

namespace {

TableClearingProblem ThreeFree() {
  TableClearingProblem p;
  p.objects = {"o0", "o1", "o2"};
  p.goal_removed = p.objects;
  return p;
}

}  // namespace

TEST_CASE("a feasible first action ends the loop at once", "[planning][backtracking]") {
  AstarPlanner planner;
  int calls = 0;
  const auto r = PlanWithBacktracking(ThreeFree(), TableClearingDomainPddl(), &planner,
                                      [&](const PlanStep&) {
                                        ++calls;
                                        return Feasibility{};
                                      },
                                      SearchLimits{});
  CHECK(r.outcome == BacktrackingOutcome::kFeasible);
  CHECK(r.iterations == 1);
  CHECK(calls == 1);
  CHECK(r.plan.size() == 3);
  CHECK(r.rejected.empty());
}

TEST_CASE("rejected first actions add ik_unfeasible facts until a feasible plan is found", "[planning][backtracking]") {
  // o0 cannot be grasped, o1 cannot be grasped: the next plan must start with grasp o2.
  AstarPlanner planner;
  const std::set<std::string> rejected = {"(grasp o0)", "(grasp o1)"};
  const auto r = PlanWithBacktracking(ThreeFree(), TableClearingDomainPddl(), &planner,
                                      [&](const PlanStep& s) {
                                        return rejected.count(s.Text()) ? Feasibility{false, "no IK solution"} : Feasibility{};
                                      },
                                      SearchLimits{});
  REQUIRE(r.outcome == BacktrackingOutcome::kFeasible);
  CHECK(r.plan.front() == PlanStep{"grasp", {"o2"}});
  CHECK(r.rejected.size() <= 2);
  for (const auto& x : r.rejected) CHECK(rejected.count(x.action.Text()));
  CHECK(r.iterations == static_cast<int>(r.rejected.size()) + 1);
  // The ik facts only forbid the first action: the plan still removes every object, cost 3.
  CHECK(r.plan.size() == 3);
  CHECK(r.cost == 3);
  for (const auto& x : r.rejected)
    CHECK(std::count(r.problem.init.begin(), r.problem.init.end(), GroundAtom{"ik_unfeasible_grasp", {x.action.args[0]}}) == 1);
  // The final problem's plan is valid on it.
  const PddlDomain d = ParseDomain(TableClearingDomainPddl(), "d");
  const PddlProblem p = ParseProblem(WriteProblemPddl(r.problem), "p", d);
  CHECK(ValidatePlan(d, p, r.plan).valid);
}

TEST_CASE("an object whose every action is rejected is dropped from the goal", "[planning][backtracking]") {
  AstarPlanner planner;
  std::vector<std::string> asked;
  const auto r = PlanWithBacktracking(ThreeFree(), TableClearingDomainPddl(), &planner,
                                      [&](const PlanStep& s) {
                                        asked.push_back(s.Text());
                                        return s.args[0] == "o1" ? Feasibility{false, "out of reach"} : Feasibility{};
                                      },
                                      SearchLimits{});
  REQUIRE(r.outcome == BacktrackingOutcome::kFeasible);
  CHECK(r.plan.front().args[0] != "o1");
  // Either the planner never started with o1, or it tried all 5 of o1's actions and dropped it.
  if (!r.dropped_objects.empty()) {
    CHECK(r.dropped_objects == std::vector<std::string>{"o1"});
    CHECK(r.rejected.size() == 5);
    CHECK(std::count(r.problem.goal_removed.begin(), r.problem.goal_removed.end(), "o1") == 0);
  }
  // Force it: the only object is o1.
  TableClearingProblem one;
  one.objects = {"o1"};
  one.goal_removed = one.objects;
  const auto s = PlanWithBacktracking(one, TableClearingDomainPddl(), &planner,
                                      [&](const PlanStep&) { return Feasibility{false, "out of reach"}; }, SearchLimits{});
  CHECK(s.dropped_objects == std::vector<std::string>{"o1"});
  CHECK(s.rejected.size() == 5);
  std::set<std::string> tried;
  for (const auto& x : s.rejected) tried.insert(x.action.Text());
  CHECK(tried == std::set<std::string>{"(grasp o1)", "(push o1 dir1)", "(push o1 dir2)", "(push o1 dir3)", "(push o1 dir4)"});
  // With o1 out of the goal the goal is empty: the empty plan is the answer.
  CHECK(s.outcome == BacktrackingOutcome::kFeasible);
  CHECK(s.plan.empty());
  CHECK(s.iterations == 6);
}

TEST_CASE("backtracking stops within 5 x objects rejections or with no plan", "[planning][backtracking]") {
  AstarPlanner planner;
  Rng rng(99);
  for (int k = 0; k < 10; ++k) {
    const TableClearingProblem prob = RandomTableClearingProblem(6, &rng);
    // Rejects everything: every object is dropped in turn, or planning fails on a blocked object.
    const auto r = PlanWithBacktracking(prob, TableClearingDomainPddl(), &planner,
                                        [](const PlanStep&) { return Feasibility{false, "never"}; }, SearchLimits{});
    CHECK(r.rejected.size() <= 5 * 6);
    CHECK(r.iterations <= 5 * 6 + 1);
    CHECK((r.outcome != BacktrackingOutcome::kFeasible || r.plan.empty()));
    if (r.outcome == BacktrackingOutcome::kNoPlan) CHECK(r.planner_status == PlanStatus::kUnsolvable);
    CHECK(r.rejected.size() == static_cast<std::size_t>(r.iterations - (r.outcome == BacktrackingOutcome::kBoundReached ? 0 : 1)));
  }
}

TEST_CASE("an empty table is solved by the empty plan", "[planning][backtracking]") {
  AstarPlanner planner;
  TableClearingProblem empty;
  const auto r = PlanWithBacktracking(empty, TableClearingDomainPddl(), &planner,
                                      [](const PlanStep&) { return Feasibility{false, "never asked"}; }, SearchLimits{});
  CHECK(r.outcome == BacktrackingOutcome::kFeasible);
  CHECK(r.plan.empty());
  CHECK(r.iterations == 1);
}

TEST_CASE("actions the state itself rules out count as infeasible when an object is dropped", "[planning][backtracking]") {
  // o1 at the table edge: pushes dir1 and dir2 would leave the table (the self-facts the
  // predicates write). Once its grasp and its two other pushes are rejected, it is dropped: the
  // planner never proposes the two ruled-out pushes, so waiting for their rejection would end in
  // "no plan" instead of reporting o1 as out of reach.
  TableClearingProblem one;
  one.objects = {"o1"};
  one.goal_removed = one.objects;
  one.init = {{"block_dir", {"o1", "o1", "dir1"}}, {"block_dir", {"o1", "o1", "dir2"}}};
  AstarPlanner planner;
  const auto r = PlanWithBacktracking(one, TableClearingDomainPddl(), &planner,
                                      [&](const PlanStep&) { return Feasibility{false, "out of reach"}; }, SearchLimits{});
  CHECK(r.dropped_objects == std::vector<std::string>{"o1"});
  std::set<std::string> tried;
  for (const auto& x : r.rejected) tried.insert(x.action.Text());
  CHECK(tried == std::set<std::string>{"(grasp o1)", "(push o1 dir3)", "(push o1 dir4)"});
  CHECK(r.outcome == BacktrackingOutcome::kFeasible);
  CHECK(r.plan.empty());
}
