// The PDDL parser, the grounder and the expanded encoding.

#include <catch2/catch.hpp>

#include <string>

#include "common/error.h"
#include "pddl/parser.h"
#include "pddl/grounder.h"
#include "pddl/plan.h"
#include "pddl/search.h"
#include "pddl/planner.h"

using namespace declutter;
using namespace declutter::pddl;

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

TEST_CASE("typed blocksworld: the Sussman anomaly needs 6 steps", "[pddl]") {
  CHECK(OptimalCost(kBlocksDomain, kSussman) == 6);
  CHECK(OptimalCost(kBlocksDomain, kSussman, SearchAlgorithm::kUniformCost) == 6);
}

TEST_CASE("gripper with constants and equality: 4 balls need 11 steps", "[pddl]") {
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

TEST_CASE("conditional effects with forall/exists/or/imply ground and solve optimally", "[pddl]") {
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

TEST_CASE("the expanded encoding has no quantifiers and the same optimum", "[pddl]") {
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

TEST_CASE("malformed PDDL is reported with file, line, column and what was expected", "[pddl]") {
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
  const PddlDomain d = ParseDomain(kLightsDomain, "lights.pddl");
  const PddlProblem p = ParseProblem(
      "(define (problem y) (:domain lights) (:objects l1 - lamp s1 - switch)"
      " (:init (wired s1 l1) (= (total-cost) 0)) (:goal (done)) (:metric minimize (total-cost)))",
      "p.pddl", d);
  try {
    Ground(d, p);
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()) == "p.pddl: no value for (press-cost s1) in :init (needed by (press s1))");
  }
}

TEST_CASE("a bad input is an invalid-input outcome of the planner, not an exception", "[pddl]") {
  AstarPlanner planner;
  PlanningInput in;
  in.domain_text = kBlocksDomain;
  in.domain_file = "blocks.pddl";
  in.problem_text = "(define (problem y) (:domain blocks) (:objects a - block)\n (:init (on a z)) (:goal (ontable a)))";
  in.problem_file = "bad.pddl";
  const PlanResult r = planner.Solve(in, SearchLimits{});
  CHECK(r.status == PlanStatus::kInvalidInput);
  CHECK(r.message == "bad.pddl:2:15: undeclared object or constant 'z'");
}

TEST_CASE("sas_plan reader: a cost beyond 64 bits is bad input, not an internal error", "[planning][pddl]") {
  // fuzz/regressions/plan: std::stoll threw std::out_of_range, which reached the user as exit code 1.
  CHECK_THROWS_WITH(ParseSasPlan("(grasp o0)\n; cost = 99999999999999999999999 (general cost)\n", "sas_plan"),
                    Catch::Contains("sas_plan:2:10: cost 99999999999999999999999 is too large"));
  CHECK(ParseSasPlan("(grasp o0)\n; cost = 123456789012345678 (general cost)\n", "p").cost == 123456789012345678LL);
}
