// The Fast Downward backend: exit-code mapping and plan reading always; running it only where it is
// installed (otherwise the test says so with a WARN and returns: Catch2 v2 has no SKIP).

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "common/error.h"
#include "common/rng.h"
#include "planning/backtracking.h"
#include "planning/fast_downward.h"
#include "planning/pddl.h"
#include "planning/pddl_plan.h"
#include "planning/search_planner.h"
#include "planning/table_problem_generator.h"

using namespace declutter;
using namespace declutter::planning;

TEST_CASE("Fast Downward exit codes map to our outcomes", "[planning][fast_downward]") {
  CHECK(MapFastDownwardExitCode(0) == PlanStatus::kSolved);
  CHECK(MapFastDownwardExitCode(2) == PlanStatus::kSolved);  // plan found, then out of time (anytime)
  CHECK(MapFastDownwardExitCode(10) == PlanStatus::kUnsolvable);
  CHECK(MapFastDownwardExitCode(11) == PlanStatus::kUnsolvable);
  CHECK(MapFastDownwardExitCode(12) == PlanStatus::kUnsolvable);
  CHECK(MapFastDownwardExitCode(20) == PlanStatus::kOutOfMemory);
  CHECK(MapFastDownwardExitCode(22) == PlanStatus::kOutOfMemory);
  CHECK(MapFastDownwardExitCode(21) == PlanStatus::kTimeout);
  CHECK(MapFastDownwardExitCode(23) == PlanStatus::kTimeout);
  CHECK(MapFastDownwardExitCode(24) == PlanStatus::kTimeout);
  CHECK(MapFastDownwardExitCode(31) == PlanStatus::kInvalidInput);
  CHECK(MapFastDownwardExitCode(33) == PlanStatus::kInvalidInput);
  CHECK(MapFastDownwardExitCode(36) == PlanStatus::kInvalidInput);
  CHECK(MapFastDownwardExitCode(34) == PlanStatus::kUnsupported);
  CHECK(MapFastDownwardExitCode(35) == PlanStatus::kFailed);
  CHECK(MapFastDownwardExitCode(-1) == PlanStatus::kFailed);
  CHECK(FastDownwardExitCodeName(34) == "SEARCH_UNSUPPORTED");
  CHECK(FastDownwardExitCodeName(99) == "unknown exit code 99");
}

TEST_CASE("the best of an anytime run's sas_plan.N files is read", "[planning][fast_downward]") {
  const ParsedPlan best = BestFastDownwardPlan({{"sas_plan.1", "(push o1 dir1)\n(grasp o1)\n(grasp o0)\n; cost = 23 (general cost)\n"},
                                                {"sas_plan.2", "(grasp o1)\n(push o0 dir3)\n(grasp o0)\n; cost = 4 (general cost)\n"},
                                                {"sas_plan.3", "(grasp o0)\n(grasp o1)\n; cost = 2 (general cost)\n"}});
  REQUIRE(best.cost);
  CHECK(*best.cost == 2);
  CHECK(best.steps == std::vector<PlanStep>{{"grasp", {"o0"}}, {"grasp", {"o1"}}});
  CHECK_THROWS_AS(BestFastDownwardPlan({{"sas_plan", "grasp o0\n"}}), BadInput);
}

TEST_CASE("FastDownwardPlanner says clearly when Fast Downward is missing", "[planning][fast_downward]") {
  FastDownwardConfig c;
  c.program = "/nonexistent/fast-downward.py";
  FastDownwardPlanner named(c);
  PlanningInput in;
  in.domain_text = TableClearingDomainPddl();
  in.problem_text = "(define (problem y) (:domain table_clearing) (:objects o0 - obj) (:init) (:goal (removed o0)))";
  const PlanResult r = named.Solve(in, SearchLimits{});
  CHECK(r.status == PlanStatus::kUnavailable);
  CHECK(r.message == "Fast Downward not found at '/nonexistent/fast-downward.py' (not an executable file)");
  if (!FindFastDownward("").empty()) {
    WARN("Fast Downward is installed (" << FindFastDownward("") << "): the not-installed message is not checked");
    return;
  }
  FastDownwardPlanner plain(FastDownwardConfig{});
  const PlanResult s = plain.Solve(in, SearchLimits{});
  CHECK(s.status == PlanStatus::kUnavailable);
  CHECK(s.message.find("Fast Downward is not installed") == 0);
  CHECK(MakePlanner("fast-downward-astar")->Solve(in, SearchLimits{}).status == PlanStatus::kUnavailable);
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
