// Uses two installed declutter libraries: the general planner solves a two-block problem, and the
// tabletop pipeline reports that a frame without valid depth has no table. Exit 0 when both behave.
#include <cmath>
#include <cstdio>
#include <limits>

#include "pddl/planner.h"
#include "perception/tabletop.h"

int main() {
  using namespace declutter;
  pddl::PlanningInput in;
  in.domain_text = R"((define (domain stack) (:requirements :strips :typing) (:types block)
    (:predicates (on ?x - block ?y - block) (clear ?x - block) (table ?x - block))
    (:action put :parameters (?x - block ?y - block)
      :precondition (and (clear ?x) (clear ?y) (table ?x))
      :effect (and (on ?x ?y) (not (clear ?y)) (not (table ?x))))))";
  in.problem_text = R"((define (problem p) (:domain stack) (:objects a b - block)
    (:init (clear a) (clear b) (table a) (table b)) (:goal (on a b))))";
  const auto planner = pddl::MakePlanner("astar");
  const pddl::PlanResult plan = planner->Solve(in, pddl::SearchLimits{});
  if (plan.status != pddl::PlanStatus::kSolved || plan.steps.size() != 1 || plan.steps[0].Text() != "(put a b)") {
    std::fprintf(stderr, "consumer: unexpected plan (%s, %zu steps)\n", pddl::ToString(plan.status), plan.steps.size());
    return 1;
  }
  perception::DepthFrame frame;
  frame.intrinsics.width = 64;
  frame.intrinsics.height = 48;
  frame.depth_m.assign(frame.size(), std::numeric_limits<float>::quiet_NaN());
  const perception::SegmentationResult r = perception::SegmentTabletop(frame, perception::SegmentationConfig{});
  if (r.status != perception::PerceptionStatus::kNoValidDepth) {
    std::fprintf(stderr, "consumer: unexpected perception status %s\n", perception::ToString(r.status));
    return 1;
  }
  std::printf("consumer: plan %s, perception %s\n", plan.steps[0].Text().c_str(), perception::ToString(r.status));
  return 0;
}
