// Search: A* against exhaustive uniform-cost search on random table-clearing problems, GBFS and
// anytime validity, the satisficing search's improvement phase, the outcomes for unsolvable tasks and
// exhausted limits, the plan format.

#include <catch2/catch.hpp>

#include <string>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/rng.h"
#include "planning/backtracking.h"
#include "pddl/fast_downward.h"
#include "pddl/heuristic.h"
#include "pddl/parser.h"
#include "pddl/grounder.h"
#include "pddl/plan.h"
#include "pddl/search.h"
#include "pddl/planner.h"
#include "planning/table_problem.h"
#include "planning/table_problem_generator.h"

using namespace declutter;
using namespace declutter::pddl;
using namespace declutter::planning;

namespace {

struct Grounded {
  PddlDomain domain;
  PddlProblem problem;
  GroundTask task;
};

Grounded GroundTable(const TableClearingProblem& prob) {
  Grounded g;
  g.domain = ParseDomain(TableClearingDomainPddl(), "table_clearing.pddl");
  g.problem = ParseProblem(WriteProblemPddl(prob), prob.name + ".pddl", g.domain);
  g.task = Ground(g.domain, g.problem);
  return g;
}

}  // namespace

TEST_CASE("A* equals exhaustive uniform-cost search on 200 random problems - every plan validates",
          "[planning][search]") {
  Rng rng(20260612);
  int solved = 0, unsolvable = 0, with_pushes = 0, gbfs_worse = 0, gbfs_first_worse = 0;
  for (int k = 0; k < 200; ++k) {
    const int n = static_cast<int>(rng.UniformInt(3, 10));
    const TableClearingProblem prob = RandomTableClearingProblem(n, &rng);
    const Grounded g = GroundTable(prob);
    INFO("problem " << k << " with " << n << " objects:\n" << WriteProblemPddl(prob));
    const SearchResult ucs = Search(g.task, SearchAlgorithm::kUniformCost, SearchLimits{});
    const SearchResult astar = Search(g.task, SearchAlgorithm::kAstar, SearchLimits{});
    const SearchResult hmax = Search(g.task, SearchAlgorithm::kAstarHmax, SearchLimits{});
    const SearchResult gbfs = Search(g.task, SearchAlgorithm::kGbfs, SearchLimits{});
    const SearchResult any = Search(g.task, SearchAlgorithm::kAnytime, SearchLimits{});
    const SearchResult wastar = Search(g.task, SearchAlgorithm::kWeightedAstar, SearchLimits{});
    REQUIRE((ucs.status == PlanStatus::kSolved || ucs.status == PlanStatus::kUnsolvable));
    REQUIRE(astar.status == ucs.status);
    REQUIRE(hmax.status == ucs.status);
    REQUIRE(gbfs.status == ucs.status);
    REQUIRE(any.status == ucs.status);
    REQUIRE(wastar.status == ucs.status);
    if (ucs.status == PlanStatus::kUnsolvable) {
      ++unsolvable;
      continue;
    }
    ++solved;
    CHECK(astar.plan.cost == ucs.plan.cost);
    CHECK(hmax.plan.cost == ucs.plan.cost);
    CHECK(any.plan.cost == ucs.plan.cost);
    CHECK(any.proven_optimal);
    CHECK(astar.proven_optimal);
    CHECK(gbfs.plan.cost >= ucs.plan.cost);
    // The default satisficing search: within 10% of the optimum (the benchmark's target) here.
    CHECK(gbfs.plan.cost * 10 <= ucs.plan.cost * 11);
    REQUIRE(!gbfs.improvements.empty());
    CHECK(gbfs.improvements.front().second >= gbfs.plan.cost);
    if (gbfs.plan.cost > ucs.plan.cost) ++gbfs_worse;
    if (gbfs.improvements.front().second > ucs.plan.cost) ++gbfs_first_worse;
    // Admissibility at the root: LM-cut and h^max never exceed the optimum.
    const auto init = InitialState(g.task);
    CHECK(MakeHeuristic(HeuristicKind::kLmCut, g.task)->Evaluate(init.data()) <= ucs.plan.cost);
    CHECK(MakeHeuristic(HeuristicKind::kMax, g.task)->Evaluate(init.data()) <= ucs.plan.cost);
    CHECK(wastar.plan.cost >= ucs.plan.cost);
    for (const SearchResult* r : {&ucs, &astar, &hmax, &gbfs, &any, &wastar}) {
      const PlanValidation v = ValidatePlan(g.domain, g.problem, PlanSteps(g.task, r->plan));
      INFO(v.error);
      CHECK(v.valid);
      CHECK(v.cost == r->plan.cost);
    }
    for (OperatorId op : ucs.plan.operators) with_pushes += g.task.action_names[g.task.operators[op.value()].action] == "push";
  }
  // The generator makes problems of every kind: solvable ones that need pushes, unsolvable ones.
  CHECK(solved >= 150);
  CHECK(unsolvable >= 1);
  CHECK(with_pushes >= 50);
  WARN("200 random problems: " << solved << " solved, " << unsolvable << " unsolvable, " << with_pushes
                               << " pushes in optimal plans, GBFS's first plan above the optimum on " << gbfs_first_worse
                               << ", the default satisficing search on " << gbfs_worse);
}

TEST_CASE("a problem with mutual blockers that cannot be pushed is proven unsolvable", "[planning][search]") {
  TableClearingProblem prob;
  prob.objects = {"o0", "o1"};
  prob.init = {{"block_grasp", {"o0", "o1"}}, {"block_grasp", {"o1", "o0"}}};
  for (const auto& d : DirectionNames()) {
    prob.init.push_back({"block_dir", {"o0", "o1", d}});
    prob.init.push_back({"block_dir", {"o1", "o0", d}});
  }
  prob.goal_removed = prob.objects;
  const Grounded g = GroundTable(prob);
  for (auto a : {SearchAlgorithm::kAstar, SearchAlgorithm::kGbfs, SearchAlgorithm::kAnytime, SearchAlgorithm::kUniformCost})
    CHECK(Search(g.task, a, SearchLimits{}).status == PlanStatus::kUnsolvable);
  // Once one push direction is free, the optimum is that push plus two grasps.
  prob.init.pop_back();  // (block_dir o1 o0 dir4) gone: o0 can be pushed along dir4
  prob.push_cost[{"o0", "dir4"}] = 13;
  const Grounded h = GroundTable(prob);
  const SearchResult r = Search(h.task, SearchAlgorithm::kAstar, SearchLimits{});
  REQUIRE(r.status == PlanStatus::kSolved);
  CHECK(r.plan.cost == 15);
  CHECK(PlanSteps(h.task, r.plan).front() == PlanStep{"push", {"o0", "dir4"}});
}

TEST_CASE("time and memory limits end the search with their own outcomes", "[planning][search]") {
  Rng rng(7);
  const Grounded g = GroundTable(RandomTableClearingProblem(40, &rng));
  SearchLimits tight_time;
  tight_time.time_limit_s = 1e-4;
  CHECK(Search(g.task, SearchAlgorithm::kUniformCost, tight_time).status == PlanStatus::kTimeout);
  SearchLimits tight_memory;
  tight_memory.memory_limit_mb = 1;
  CHECK(Search(g.task, SearchAlgorithm::kUniformCost, tight_memory).status == PlanStatus::kOutOfMemory);
  SearchLimits bad;
  bad.time_limit_s = 0;
  CHECK_THROWS_AS(Search(g.task, SearchAlgorithm::kAstar, bad), BadInput);
}

TEST_CASE("the planners by name solve through the common interface", "[planning][search]") {
  Rng rng(11);
  TableClearingProblem prob = RandomTableClearingProblem(8, &rng);
  PlanningInput in;
  in.domain_text = TableClearingDomainPddl();
  in.problem_text = WriteProblemPddl(prob);
  long long optimum = -1;
  for (const std::string& name : BuiltinPlannerNames()) {
    auto planner = MakePlanner(name);
    CHECK(planner->Name() == name);
    const PlanResult r = planner->Solve(in, SearchLimits{});
    REQUIRE(r.status == PlanStatus::kSolved);
    if (planner->Optimal()) {
      if (optimum < 0) optimum = r.cost;
      CHECK(r.cost == optimum);
    }
  }
  CHECK_THROWS_AS(MakePlanner("dijkstra"), BadInput);
}

TEST_CASE("sas_plan text round-trips and the validator rejects bad plans", "[planning][search]") {
  const std::vector<PlanStep> steps = {{"push", {"o1", "dir2"}}, {"grasp", {"o1"}}, {"grasp", {"o0"}}};
  const std::string text = WriteSasPlan(steps, 7, false);
  CHECK(text == "(push o1 dir2)\n(grasp o1)\n(grasp o0)\n; cost = 7 (general cost)\n");
  const ParsedPlan parsed = ParseSasPlan(text, "sas_plan");
  CHECK(parsed.steps == steps);
  REQUIRE(parsed.cost);
  CHECK(*parsed.cost == 7);
  CHECK(ParseSasPlan("(GRASP O1) ; comment\n\n", "x").steps == std::vector<PlanStep>{{"grasp", {"o1"}}});
  try {
    ParseSasPlan("(grasp o1)\n  grasp o2\n", "plan.txt");
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()) == "plan.txt:2:3: expected '(action args...)' or a ';' comment");
  }

  TableClearingProblem prob;
  prob.objects = {"o0", "o1"};
  prob.init = {{"block_grasp", {"o1", "o0"}}};
  prob.push_cost[{"o1", "dir2"}] = 5;
  prob.goal_removed = prob.objects;
  const PddlDomain d = ParseDomain(TableClearingDomainPddl(), "table_clearing.pddl");
  const PddlProblem p = ParseProblem(WriteProblemPddl(prob), "p.pddl", d);
  const PlanValidation ok = ValidatePlan(d, p, {{"grasp", {"o1"}}, {"grasp", {"o0"}}});
  CHECK(ok.valid);
  CHECK(ok.cost == 2);
  const PlanValidation pushed = ValidatePlan(d, p, {{"push", {"o1", "dir2"}}, {"grasp", {"o0"}}, {"grasp", {"o1"}}});
  CHECK(pushed.valid);
  CHECK(pushed.cost == 7);
  const PlanValidation blocked = ValidatePlan(d, p, {{"grasp", {"o0"}}, {"grasp", {"o1"}}});
  CHECK_FALSE(blocked.valid);
  CHECK(blocked.failed_step == 0);
  CHECK(blocked.error == "step 1 (grasp o0): precondition does not hold");
  const PlanValidation twice = ValidatePlan(d, p, {{"grasp", {"o1"}}, {"grasp", {"o1"}}});
  CHECK(twice.failed_step == 1);
  const PlanValidation short_plan = ValidatePlan(d, p, {{"grasp", {"o1"}}});
  CHECK_FALSE(short_plan.valid);
  CHECK(short_plan.error == "the goal does not hold after the last step");
  CHECK(ValidatePlan(d, p, {{"grasp", {"dir1"}}}).error == "step 1 (grasp dir1): 'dir1' is not of type 'obj'");
  CHECK(ValidatePlan(d, p, {{"lift", {"o1"}}}).error == "step 1 (lift o1): unknown action 'lift'");
}

TEST_CASE("planner configs load from JSON and name the bad field", "[planning][search]") {
  const auto ok = ParseJson(R"({"time_limit_s": 2.5, "memory_limit_mb": 64, "improve_evaluations_x": 0.5})", "limits.json");
  const SearchLimits l = ConfigFromJson<SearchLimits>(ok, "limits.json");
  CHECK(l.time_limit_s == 2.5);
  CHECK(l.memory_limit_mb == 64);
  CHECK(l.improve_evaluations_x == 0.5);
  auto error = [](const std::string& text, auto config) {
    try {
      ConfigFromJson(ParseJson(text, "c.json"), "c.json", config);
    } catch (const BadInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error(R"({"time_limit_s": 0})", SearchLimits{}).find("c.json: $.time_limit_s") != std::string::npos);
  CHECK(error(R"({"time_limit": 3})", SearchLimits{}).find("c.json: $.time_limit: unknown field") != std::string::npos);
  CHECK(error(R"({"improve_evaluations_x": -1})", SearchLimits{}).find("$.improve_evaluations_x") != std::string::npos);
  CHECK(error(R"({"stack_probability": 1.5})", RandomProblemConfig{}).find("$.stack_probability") != std::string::npos);
  CHECK(error(R"({"mode": "fast"})", FastDownwardConfig{}).find("$.mode") != std::string::npos);
  const FastDownwardConfig fd = ConfigFromJson<FastDownwardConfig>(ParseJson(R"({"mode": "anytime"})", "f"), "f");
  CHECK(fd.mode == FastDownwardMode::kAnytime);
}

TEST_CASE("the default satisficing search repairs a first GBFS plan that buys a blocker's removal with an expensive push",
          "[planning][search]") {
  // o0 and o5 block each other's grasp and o5 blocks o2's. Pushing o0 (cost 1, its only free direction)
  // frees o5, whose grasp frees o2: optimum 1 + 3 grasps. h^FF's best supporters count a push of o0 and a
  // push of o2 (8 - 3 = 5 at the start), while after the 149-cost push of o5 only the three grasps
  // remain (h = 3): GBFS, which ignores the cost paid, takes that push.
  TableClearingProblem prob;
  prob.objects = {"o0", "o2", "o5"};
  prob.init = {{"block_grasp", {"o0", "o5"}}, {"block_grasp", {"o5", "o0"}}, {"block_grasp", {"o5", "o2"}}};
  for (const char* d : {"dir1", "dir3", "dir4"}) prob.init.push_back({"block_dir", {"o2", "o0", d}});
  for (const char* d : {"dir1", "dir3", "dir4"}) prob.init.push_back({"block_dir", {"o0", "o5", d}});
  prob.init.push_back({"block_dir", {"o0", "o2", "dir1"}});
  prob.push_cost[{"o5", "dir2"}] = 149;
  prob.push_cost[{"o2", "dir3"}] = 21;
  prob.push_cost[{"o2", "dir4"}] = 149;
  prob.goal_removed = prob.objects;
  const Grounded g = GroundTable(prob);
  SearchLimits first_only;
  first_only.improve_evaluations_x = 0;
  const SearchResult first = Search(g.task, SearchAlgorithm::kGbfs, first_only);
  const SearchResult sat = Search(g.task, SearchAlgorithm::kGbfs, SearchLimits{});
  const SearchResult opt = Search(g.task, SearchAlgorithm::kAstar, SearchLimits{});
  REQUIRE(first.status == PlanStatus::kSolved);
  REQUIRE(sat.status == PlanStatus::kSolved);
  REQUIRE(opt.status == PlanStatus::kSolved);
  CHECK(opt.plan.cost == 4);
  CHECK(first.plan.cost == 152);
  CHECK(PlanSteps(g.task, first.plan).front() == PlanStep{"push", {"o5", "dir2"}});
  CHECK(first.improvements.size() == 1);
  // The restarting weighted A* rounds find the optimum within their evaluation budget and prove it.
  CHECK(sat.plan.cost == 4);
  CHECK(PlanSteps(g.task, sat.plan).front() == PlanStep{"push", {"o0", "dir2"}});
  CHECK(sat.proven_optimal);
  REQUIRE(sat.improvements.size() == 2);
  CHECK(sat.improvements[0].second == 152);
  CHECK(sat.improvements[1].second == 4);
  CHECK(sat.stats.evaluations <= first.stats.evaluations * 5);  // the first search's plus 4 x as many
  for (const SearchResult* r : {&first, &sat}) {
    const PlanValidation v = ValidatePlan(g.domain, g.problem, PlanSteps(g.task, r->plan));
    CHECK(v.valid);
    CHECK(v.cost == r->plan.cost);
  }
  // A budget in evaluations, not seconds: the same task gives the same plan.
  CHECK(Search(g.task, SearchAlgorithm::kGbfs, SearchLimits{}).plan.operators == sat.plan.operators);
}
