// The table-clearing domain (planning/domains/table_clearing.pddl) and the problems the symbolic
// state writes, through the general planner (pddl/): the domain's signature, grounding, the expanded
// encoding, error reporting, and Fast Downward where installed.

#include <catch2/catch.hpp>

#include <string>

#include "common/error.h"
#include "common/rng.h"
#include "pddl/fast_downward.h"
#include "pddl/grounder.h"
#include "pddl/parser.h"
#include "pddl/plan.h"
#include "pddl/planner.h"
#include "pddl/search.h"
#include "planning/backtracking.h"
#include "planning/table_problem.h"
#include "planning/table_problem_generator.h"

using namespace declutter;
using namespace declutter::pddl;
using namespace declutter::planning;

namespace {

long long OptimalCost(const std::string& domain, const std::string& problem) {
  const PddlDomain d = ParseDomain(domain, "d.pddl");
  const PddlProblem p = ParseProblem(problem, "p.pddl", d);
  const GroundTask t = Ground(d, p);
  const SearchResult r = Search(t, SearchAlgorithm::kAstar, SearchLimits{});
  REQUIRE(r.status == PlanStatus::kSolved);
  const PlanValidation v = ValidatePlan(d, p, PlanSteps(t, r.plan));
  INFO(v.error);
  REQUIRE(v.valid);
  CHECK(v.cost == r.plan.cost);
  return r.plan.cost;
}

}  // namespace

TEST_CASE("the table-clearing domain parses with its thesis signature", "[planning][pddl]") {
  const PddlDomain d = ParseDomain(TableClearingDomainPddl(), "table_clearing.pddl");
  CHECK(d.name == "table_clearing");
  CHECK(d.types == std::vector<std::string>{"object", "obj", "direction"});
  REQUIRE(d.PredicateIndex("block_dir") >= 0);
  CHECK(d.predicates[d.PredicateIndex("block_dir")].arg_types.size() == 3);
  CHECK(d.predicates[d.PredicateIndex("ik_unfeasible_dir")].arg_types.size() == 2);
  REQUIRE(d.actions.size() == 2);
  CHECK(d.actions[d.ActionIndex("grasp")].params.size() == 1);
  CHECK(d.actions[d.ActionIndex("push")].params.size() == 2);
  CHECK(d.has_total_cost);
  CHECK(d.FunctionIndex("push-cost") >= 0);
}

TEST_CASE("WriteProblemPddl output parses and grounds without conditional effects", "[planning][pddl]") {
  TableClearingProblem prob;
  prob.objects = {"o0", "o1", "o2"};
  prob.init = {{"on", {"o1", "o0"}}, {"block_grasp", {"o2", "o0"}}, {"block_dir", {"o0", "o2", "dir1"}},
               {"ik_unfeasible_grasp", {"o2"}}};
  prob.push_cost[{"o2", "dir1"}] = 8;
  prob.goal_removed = {"o0", "o1", "o2"};
  const PddlDomain d = ParseDomain(TableClearingDomainPddl(), "table_clearing.pddl");
  const PddlProblem p = ParseProblem(WriteProblemPddl(prob), "p.pddl", d);
  CHECK(p.objects.size() == 7);
  CHECK(p.init.size() == 4);
  CHECK(p.minimize_total_cost);
  CHECK(p.function_values.size() == 12);
  const GroundTask t = Ground(d, p);
  // The (when p (not p)) effects became plain deletes: no conditional effect is left.
  CHECK_FALSE(t.has_conditional_effects);
  // Reachability: only atoms that can hold survive (the 4 init facts and the 3 removed atoms).
  CHECK(t.num_atoms() == 7);
  // 3 grasps + 12 pushes: the stacked o0 and o1 are pushable once o1 is grasped (for o1 itself the
  // relaxed reachability cannot see that grasping it also removes it).
  int pushes = 0, grasps = 0;
  for (const auto& op : t.operators) (t.action_names[op.action] == "push" ? pushes : grasps)++;
  CHECK(grasps == 3);
  CHECK(pushes == 12);
  for (const auto& op : t.operators) {
    if (t.action_names[op.action] != "push") continue;
    const bool costly = t.object_names[op.args[0]] == "o2" && t.object_names[op.args[1]] == "dir1";
    CHECK(op.cost == (costly ? 8 : 1));
    // push o2 dir1: (not (removed o2)) and (not (block_dir o0 o2 dir1)) remain; every other literal
    // is about an atom that never holds (no on involving o2, no ik fact) and was evaluated away.
    if (costly) CHECK(op.pre.neg.size() == 2);
  }
}

TEST_CASE("the expanded table-clearing encoding has no quantifier and no conditional effect", "[planning][pddl]") {
  TableClearingProblem prob;
  prob.objects = {"o0", "o1", "o2"};
  prob.init = {{"on", {"o1", "o0"}}, {"block_grasp", {"o2", "o1"}}, {"block_grasp", {"o1", "o2"}}};
  prob.push_cost[{"o2", "dir3"}] = 5;
  prob.goal_removed = prob.objects;
  const PddlDomain d = ParseDomain(TableClearingDomainPddl(), "table_clearing.pddl");
  const PddlProblem p = ParseProblem(WriteProblemPddl(prob), "p.pddl", d);
  const ExpandedPddl e = WriteExpandedPddl(d, p);
  CHECK(e.domain.find("exists") == std::string::npos);
  CHECK(e.domain.find("forall") == std::string::npos);
  CHECK(e.domain.find("when") == std::string::npos);
  CHECK(e.domain.find("(:constants o0 - obj o1 - obj o2 - obj dir1 - direction") != std::string::npos);
  CHECK(OptimalCost(e.domain, e.problem) == OptimalCost(TableClearingDomainPddl(), WriteProblemPddl(prob)));
}

TEST_CASE("a missing push cost is named at grounding", "[planning][pddl]") {
  const PddlDomain d = ParseDomain(TableClearingDomainPddl(), "table_clearing.pddl");
  const PddlProblem p = ParseProblem(
      "(define (problem y) (:domain table_clearing) (:objects o0 - obj dir1 dir2 dir3 dir4 - direction)"
      " (:init (= (total-cost) 0)) (:goal (removed o0)) (:metric minimize (total-cost)))",
      "p.pddl", d);
  try {
    Ground(d, p);
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()) == "p.pddl: no value for (push-cost o0 dir1) in :init (needed by (push o0 dir1))");
  }
}

TEST_CASE("a bad table-clearing problem is an invalid-input outcome of the planner", "[planning][pddl]") {
  AstarPlanner planner;
  PlanningInput in;
  in.domain_text = TableClearingDomainPddl();
  in.domain_file = "table_clearing.pddl";
  in.problem_text = "(define (problem y) (:domain table_clearing) (:objects o0 - obj)\n (:init (on o0 o7)) (:goal (removed o0)))";
  in.problem_file = "bad.pddl";
  const PlanResult r = planner.Solve(in, SearchLimits{});
  CHECK(r.status == PlanStatus::kInvalidInput);
  CHECK(r.message == "bad.pddl:2:16: undeclared object or constant 'o7'");
}

TEST_CASE("Fast Downward, where installed, agrees with the built-in A* and passes the validator",
          "[planning][fast_downward]") {
  const std::string fd = FindFastDownward("");
  if (fd.empty()) {
    WARN("SKIPPED: Fast Downward is not installed (no fast-downward.py on PATH, DECLUTTER_FAST_DOWNWARD unset)");
    return;
  }
  Rng rng(5);
  AstarPlanner astar;
  const PddlDomain d = ParseDomain(TableClearingDomainPddl(), "d");
  for (int k = 0; k < 3; ++k) {
    PlanningInput in;
    in.domain_text = TableClearingDomainPddl();
    in.problem_text = WriteProblemPddl(RandomTableClearingProblem(6, &rng));
    const PddlProblem p = ParseProblem(in.problem_text, "p", d);
    const PlanResult ours = astar.Solve(in, SearchLimits{});
    for (auto mode : {FastDownwardMode::kOptimal, FastDownwardMode::kSatisficing}) {
      FastDownwardConfig c;
      c.mode = mode;
      SearchLimits limits;
      limits.time_limit_s = 60;
      const PlanResult theirs = FastDownwardPlanner(c).Solve(in, limits);
      INFO(theirs.message);
      REQUIRE(theirs.status == ours.status);
      if (ours.status != PlanStatus::kSolved) continue;
      const PlanValidation v = ValidatePlan(d, p, theirs.steps);
      CHECK(v.valid);
      CHECK(v.cost == theirs.cost);
      if (mode == FastDownwardMode::kOptimal) CHECK(theirs.cost == ours.cost);
    }
  }
}
