#pragma once
/// @file
/// The ground, integer-indexed task (house rule 5) and the grounder that builds it from the lifted
/// PDDL.
///
/// Grounding (in the spirit of Helmert, "Concise finite-domain representations for PDDL planning
/// tasks", AIJ 2009, but without derived predicates): a relaxed reachability fixpoint over the action
/// instances finds the atoms that can ever hold; every quantifier is expanded over the finite objects
/// of its type into plain literals; static atoms and unreachable atoms are evaluated away; preconditions
/// are brought to disjunctive normal form (one ground operator per disjunct); an effect
/// `(when (and p c) (not p))` becomes `(when c (not p))`, so `(when p (not p))` is a plain delete, and
/// the conditional effects that remain are kept as such.

#include <cstdint>
#include <string>
#include <vector>

#include "common/ids.h"
#include "pddl/parser.h"

namespace declutter::pddl {

struct OperatorIdTag {};
/// Index of a ground operator in GroundTask::operators.
using OperatorId = TypedId<OperatorIdTag>;

/// A conjunction of atom literals (atom indices into GroundTask::atoms).
struct GroundCondition {
  std::vector<int> pos;  ///< atoms that must hold
  std::vector<int> neg;  ///< atoms that must not hold
  bool empty() const { return pos.empty() && neg.empty(); }
};

/// One (possibly conditional) effect: if `condition` holds before the operator, `atom` is added or
/// deleted. Deletes are applied before adds (PDDL semantics: an add wins over a delete).
struct GroundEffect {
  GroundCondition condition;  ///< empty: unconditional
  int atom = -1;
  bool add = true;
};

/// A ground operator.
struct GroundOperator {
  int action = -1;        ///< index into PddlDomain::actions
  std::vector<int> args;  ///< object indices of the action's parameters
  GroundCondition pre;
  std::vector<GroundEffect> effects;
  int cost = 1;           ///< non-negative integer cost
};

/// A ground task: the fluent atoms, the initial state, the operators and the goal. Search and
/// heuristics read only the integer parts; `atom_names` and `Name()` are for output.
struct GroundTask {
  std::vector<std::string> atom_names;     ///< "(on o1 o2)" per atom (output only)
  std::vector<int> init;                   ///< atoms true initially (sorted)
  std::vector<GroundOperator> operators;
  std::vector<GroundCondition> goal;       ///< disjunction of conjunctions; empty: unsolvable
  bool has_conditional_effects = false;    ///< some effect has a non-empty condition
  bool unit_cost = true;                   ///< no :metric: every operator costs 1
  std::vector<std::string> action_names;   ///< from the domain (output only)
  std::vector<std::string> object_names;   ///< from the problem (output only)

  int num_atoms() const { return static_cast<int>(atom_names.size()); }
  /// The step text of operator `op`, e.g. "(push o1 dir2)".
  std::string Name(OperatorId op) const;
};

/// Limits of the grounder (bounded work, house rules).
struct GroundingLimits {
  std::size_t max_operators = 2000000;   ///< ground operators before giving up (BadInput)
  std::size_t max_dnf_terms = 4096;      ///< disjuncts of one normalised precondition
};

/// Grounds `problem` of `domain`. Throws BadInput naming the file for a missing cost value, a negative
/// cost, or a task beyond `limits`.
GroundTask Ground(const PddlDomain& domain, const PddlProblem& problem, const GroundingLimits& limits = {});

}  // namespace declutter::pddl
