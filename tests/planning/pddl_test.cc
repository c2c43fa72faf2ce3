// The PDDL parser, the grounder and the expanded encoding.

#include <catch2/catch.hpp>

#include <string>

#include "common/error.h"
#include "planning/backtracking.h"
#include "planning/pddl.h"
#include "planning/pddl_grounder.h"
#include "planning/pddl_plan.h"
#include "planning/search.h"
#include "planning/search_planner.h"
#include "planning/table_problem.h"

using namespace declutter;
using namespace declutter::planning;

namespace {

// A typed blocksworld (4 operators), with the classic Sussman anomaly.
const char* kBlocksDomain = R"(
(define (domain blocks)
  (:requirements :strips :typing)
  (:types block)
  (:predicates (on ?x - block ?y - block) (ontable ?x - block) (clear ?x - block) (handempty) (holding ?x - block))
  (:action pick-up :parameters (?x - block)
    :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))
  (:action put-down :parameters (?x - block)
    :precondition (holding ?x)
    :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))
  (:action stack :parameters (?x - block ?y - block)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))
  (:action unstack :parameters (?x - block ?y - block)
    :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y)))))
)";
const char* kSussman = R"(
(define (problem sussman) (:domain blocks)
  (:objects a b c - block)
  (:init (clear b) (clear c) (ontable a) (ontable b) (on c a) (handempty))
  (:goal (and (on a b) (on b c))))
)";

// Gripper (typed, with :equality and a type hierarchy).
const char* kGripperDomain = R"(
(define (domain gripper-typed)
  (:requirements :strips :typing :equality)
  (:types room ball gripper - object)
  (:constants left right - gripper)
  (:predicates (at-robby ?r - room) (at ?b - ball ?r - room) (free ?g - gripper) (carry ?o - ball ?g - gripper))
  (:action move :parameters (?from ?to - room)
    :precondition (and (at-robby ?from) (not (= ?from ?to)))
    :effect (and (at-robby ?to) (not (at-robby ?from))))
  (:action pick :parameters (?obj - ball ?room - room ?g - gripper)
    :precondition (and (at ?obj ?room) (at-robby ?room) (free ?g))
    :effect (and (carry ?obj ?g) (not (at ?obj ?room)) (not (free ?g))))
  (:action drop :parameters (?obj - ball ?room - room ?g - gripper)
    :precondition (and (carry ?obj ?g) (at-robby ?room))
    :effect (and (at ?obj ?room) (free ?g) (not (carry ?obj ?g)))))
)";
const char* kGripper4 = R"(
(define (problem gripper-4) (:domain gripper-typed)
  (:objects rooma roomb - room ball1 ball2 ball3 ball4 - ball)
  (:init (at-robby rooma) (free left) (free right)
         (at ball1 rooma) (at ball2 rooma) (at ball3 rooma) (at ball4 rooma))
  (:goal (and (at ball1 roomb) (at ball2 roomb) (at ball3 roomb) (at ball4 roomb))))
)";

// Conditional effects, forall/exists in preconditions and effects, disjunction, implication, costs.
const char* kLightsDomain = R"(
(define (domain lights)
  (:requirements :typing :negative-preconditions :conditional-effects :existential-preconditions
                 :universal-preconditions :disjunctive-preconditions :action-costs :equality)
  (:types lamp switch)
  (:predicates (on ?l - lamp) (wired ?s - switch ?l - lamp) (broken ?l - lamp) (done))
  (:functions (total-cost) - number (press-cost ?s - switch) - number)
  ; press: toggles every lamp wired to the switch (conditional effects under forall)
  (:action press :parameters (?s - switch)
    :precondition (exists (?l - lamp) (and (wired ?s ?l) (not (broken ?l))))
    :effect (and (forall (?l - lamp) (when (and (wired ?s ?l) (on ?l)) (not (on ?l))))
                 (forall (?l - lamp) (when (and (wired ?s ?l) (not (on ?l))) (on ?l)))
                 (increase (total-cost) (press-cost ?s))))
  ; finish: every unbroken lamp on, or (imply) nothing broken
  (:action finish :parameters ()
    :precondition (and (forall (?l - lamp) (or (broken ?l) (on ?l))) (imply (exists (?l - lamp) (broken ?l)) (not (done))))
    :effect (and (done) (forall (?l - lamp) (when (on ?l) (not (on ?l)))) (increase (total-cost) 1))))
)";
const char* kLightsProblem = R"(
(define (problem lights-1) (:domain lights)
  (:objects l1 l2 l3 - lamp s1 s2 s3 - switch)
  (:init (wired s1 l1) (wired s1 l2) (wired s2 l2) (wired s3 l3) (wired s3 l1) (on l2)
         (= (press-cost s1) 1) (= (press-cost s2) 5) (= (press-cost s3) 2) (= (total-cost) 0))
  (:goal (done))
  (:metric minimize (total-cost)))
)";

std::string ErrorOf(const std::string& domain, const std::string& problem = "") {
  try {
    const PddlDomain d = ParseDomain(domain, "d.pddl");
    if (!problem.empty()) ParseProblem(problem, "p.pddl", d);
  } catch (const BadInput& e) {
    return e.what();
  }
  return "";
}

long long OptimalCost(const std::string& domain, const std::string& problem, SearchAlgorithm a = SearchAlgorithm::kAstar) {
  const PddlDomain d = ParseDomain(domain, "d.pddl");
  const PddlProblem p = ParseProblem(problem, "p.pddl", d);
  const GroundTask t = Ground(d, p);
  const SearchResult r = Search(t, a, SearchLimits{});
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

TEST_CASE("typed blocksworld: the Sussman anomaly needs 6 steps", "[planning][pddl]") {
  CHECK(OptimalCost(kBlocksDomain, kSussman) == 6);
  CHECK(OptimalCost(kBlocksDomain, kSussman, SearchAlgorithm::kUniformCost) == 6);
}

TEST_CASE("gripper with constants and equality: 4 balls need 11 steps", "[planning][pddl]") {
  const PddlDomain d = ParseDomain(kGripperDomain, "g.pddl");
  CHECK(d.constants.size() == 2);
  const PddlProblem p = ParseProblem(kGripper4, "g4.pddl", d);
  CHECK(p.objects.size() == 8);
  CHECK_FALSE(p.minimize_total_cost);
  const GroundTask t = Ground(d, p);
  // move: 2 (from != to), pick/drop: 4 balls x 2 rooms x 2 grippers each.
  CHECK(t.operators.size() == 2 + 16 + 16);
  CHECK(OptimalCost(kGripperDomain, kGripper4) == 11);
  CHECK(OptimalCost(kGripperDomain, kGripper4, SearchAlgorithm::kUniformCost) == 11);
}

TEST_CASE("conditional effects with forall/exists/or/imply ground and solve optimally", "[planning][pddl]") {
  const PddlDomain d = ParseDomain(kLightsDomain, "l.pddl");
  const PddlProblem p = ParseProblem(kLightsProblem, "l1.pddl", d);
  const GroundTask t = Ground(d, p);
  CHECK(t.has_conditional_effects);
  // Lamps l1 l2 l3, l2 on. s1 toggles l1 l2, s2 toggles l2, s3 toggles l3 l1. All on: s3 then
  // s2... exhaustively: press s1 (l1 on, l2 off), s2 (l2 on), s3 (l3 on, l1 off) ... the cheapest is
  // s3 (l1 l3 on) = 2, then finish = 1: cost 3.
  const long long ucs = OptimalCost(kLightsDomain, kLightsProblem, SearchAlgorithm::kUniformCost);
  CHECK(ucs == 3);
  CHECK(OptimalCost(kLightsDomain, kLightsProblem, SearchAlgorithm::kAstar) == ucs);
  CHECK(OptimalCost(kLightsDomain, kLightsProblem, SearchAlgorithm::kAstarHmax) == ucs);
  const SearchResult g = Search(t, SearchAlgorithm::kGbfs, SearchLimits{});
  REQUIRE(g.status == PlanStatus::kSolved);
  CHECK(ValidatePlan(d, p, PlanSteps(t, g.plan)).valid);
}

TEST_CASE("the expanded encoding has no quantifiers and the same optimum", "[planning][pddl]") {
  for (const auto& [dom, prob] : {std::pair<const char*, const char*>{kLightsDomain, kLightsProblem},
                                  {kGripperDomain, kGripper4}}) {
    const PddlDomain d = ParseDomain(dom, "d.pddl");
    const PddlProblem p = ParseProblem(prob, "p.pddl", d);
    const ExpandedPddl e = WriteExpandedPddl(d, p);
    CHECK(e.domain.find("exists") == std::string::npos);
    CHECK(e.domain.find("forall") == std::string::npos);
    CHECK(e.domain.find("imply") == std::string::npos);
    CHECK(e.problem.find(":objects") == std::string::npos);
    CHECK(OptimalCost(e.domain, e.problem) == OptimalCost(dom, prob));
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

TEST_CASE("malformed PDDL is reported with file, line, column and what was expected", "[planning][pddl]") {
  // Unclosed parenthesis: reported at the '(' that is never closed.
  CHECK(ErrorOf("(define (domain x)\n  (:predicates (p ?x)\n") == "d.pddl:2:3: '(' is never closed (end of file reached)");
  CHECK(ErrorOf("(define (domain x))\n)") == "d.pddl:2:1: unexpected ')' (no matching '(')");
  // Undeclared predicate in an action, at its name.
  CHECK(ErrorOf("(define (domain x) (:predicates (p))\n (:action a :parameters ()\n   :precondition (q) :effect (p)))") ==
        "d.pddl:3:19: undeclared predicate 'q'");
  // Arity mismatch, at the atom.
  CHECK(ErrorOf("(define (domain x) (:predicates (p ?a))\n (:action a :parameters (?v)\n   :precondition (p ?v ?v) :effect (p ?v)))") ==
        "d.pddl:3:18: arity mismatch: predicate 'p' takes 1 argument(s), got 2");
  // Undeclared type, at the type name.
  CHECK(ErrorOf("(define (domain x) (:requirements :typing) (:types a)\n (:predicates (p ?v - b)))") ==
        "d.pddl:2:23: undeclared type 'b'");
  // Undeclared variable.
  CHECK(ErrorOf("(define (domain x) (:predicates (p ?a))\n (:action a :parameters (?v) :precondition (p ?w) :effect (p ?v)))") ==
        "d.pddl:2:47: undeclared variable '?w'");
  // Unsupported requirement.
  CHECK(ErrorOf("(define (domain x) (:requirements :fluents))") == "d.pddl:1:35: unsupported requirement ':fluents'");
  // Expected a variable list.
  CHECK(ErrorOf("(define (domain x) (:predicates (p ?a))\n (:action a :parameters (?v) :precondition (exists ?x (p ?x)) :effect (p ?v)))")
            .find("d.pddl:2:52: expected a variable list") == 0);
  // Problem errors: undeclared object, wrong type, wrong domain, missing goal.
  const std::string dom = "(define (domain x) (:types t u) (:predicates (p ?a - t)))";
  CHECK(ErrorOf(dom, "(define (problem y) (:domain x) (:objects a - t)\n  (:init (p b)) (:goal (p a)))") ==
        "p.pddl:2:13: undeclared object or constant 'b'");
  CHECK(ErrorOf(dom, "(define (problem y) (:domain x) (:objects a - t c - u)\n  (:init (p c)) (:goal (p a)))") ==
        "p.pddl:2:13: type mismatch: 'c' is of type 'u', argument 1 of 'p' is of type 't'");
  CHECK(ErrorOf(dom, "(define (problem y)\n (:domain z) (:goal (and)))") ==
        "p.pddl:2:11: problem is for domain 'z', but the domain is 'x'");
  CHECK(ErrorOf(dom, "(define (problem y) (:domain x))") == "p.pddl:1:1: problem has no '(:goal ...)'");
  // A missing cost value is named at grounding.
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

TEST_CASE("a bad input is an invalid-input outcome of the planner, not an exception", "[planning][pddl]") {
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

TEST_CASE("sas_plan reader: a cost beyond 64 bits is bad input, not an internal error", "[planning][pddl]") {
  // fuzz/regressions/plan: std::stoll threw std::out_of_range, which reached the user as exit code 1.
  CHECK_THROWS_WITH(ParseSasPlan("(grasp o0)\n; cost = 99999999999999999999999 (general cost)\n", "sas_plan"),
                    Catch::Contains("sas_plan:2:10: cost 99999999999999999999999 is too large"));
  CHECK(ParseSasPlan("(grasp o0)\n; cost = 123456789012345678 (general cost)\n", "p").cost == 123456789012345678LL);
}
