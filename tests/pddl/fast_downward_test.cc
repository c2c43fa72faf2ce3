// The Fast Downward backend: exit-code mapping and plan reading always; running it only where it is
// installed (otherwise the test says so with a WARN and returns: Catch2 v2 has no SKIP).

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "common/error.h"
#include "pddl/fast_downward.h"
#include "pddl/parser.h"
#include "pddl/plan.h"
#include "pddl/planner.h"

using namespace declutter;
using namespace declutter::pddl;

namespace {

const char* kDomain = R"(
(define (domain switch)
  (:requirements :strips :typing)
  (:types lamp)
  (:predicates (on ?l - lamp))
  (:action turn-on :parameters (?l - lamp) :precondition (and) :effect (on ?l)))
)";

}  // namespace

TEST_CASE("Fast Downward exit codes map to our outcomes", "[pddl][fast_downward]") {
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

TEST_CASE("the best of an anytime run's sas_plan.N files is read", "[pddl][fast_downward]") {
  const ParsedPlan best = BestFastDownwardPlan({{"sas_plan.1", "(push o1 dir1)\n(grasp o1)\n(grasp o0)\n; cost = 23 (general cost)\n"},
                                                {"sas_plan.2", "(grasp o1)\n(push o0 dir3)\n(grasp o0)\n; cost = 4 (general cost)\n"},
                                                {"sas_plan.3", "(grasp o0)\n(grasp o1)\n; cost = 2 (general cost)\n"}});
  REQUIRE(best.cost);
  CHECK(*best.cost == 2);
  CHECK(best.steps == std::vector<PlanStep>{{"grasp", {"o0"}}, {"grasp", {"o1"}}});
  CHECK_THROWS_AS(BestFastDownwardPlan({{"sas_plan", "grasp o0\n"}}), BadInput);
}

TEST_CASE("FastDownwardPlanner says clearly when Fast Downward is missing", "[pddl][fast_downward]") {
  FastDownwardConfig c;
  c.program = "/nonexistent/fast-downward.py";
  FastDownwardPlanner named(c);
  PlanningInput in;
  in.domain_text = kDomain;
  in.problem_text = "(define (problem y) (:domain switch) (:objects a - lamp) (:init) (:goal (on a)))";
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
