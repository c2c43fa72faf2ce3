#pragma once
/// @file
/// PDDL: the lifted task as parsed (domain and problem), and the parser.
///
/// Supported requirements: :strips :typing :negative-preconditions :equality
/// :existential-preconditions :universal-preconditions :quantified-preconditions
/// :conditional-effects :disjunctive-preconditions :action-costs (:adl implies the lot).
/// Action costs are `(increase (total-cost) N)` or `(increase (total-cost) (f args))` with `f` a static
/// numeric function whose values the problem's init gives as `(= (f objs) N)`, N a non-negative integer.
/// Names are case-insensitive (stored in lower case). Every error is a BadInput
/// "file:line:column: what was expected / what is wrong".

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace declutter::pddl {

/// A position in a PDDL text (1-based line and column).
struct SourceLoc {
  int line = 0;    ///< 1-based line
  int column = 0;  ///< 1-based column
};

/// A term: a variable (slot in the binding of the enclosing action or formula) or an object.
struct PddlTerm {
  int var = -1;     ///< variable slot, or -1
  int object = -1;  ///< object index (domain constants first, then problem objects), or -1
  SourceLoc loc;
};

/// A lifted atom `(predicate terms...)`.
struct PddlAtom {
  int predicate = -1;  ///< index into PddlDomain::predicates
  std::vector<PddlTerm> args;
};

/// A quantified or parameter variable.
struct PddlVariable {
  std::string name;  ///< with the leading '?'
  int type = 0;      ///< index into PddlDomain::types
  int slot = 0;      ///< index in the binding vector
};

/// Kinds of formulas (preconditions, effect conditions, goals).
enum class FormulaKind { kTrue, kAtom, kEquals, kNot, kAnd, kOr, kImply, kExists, kForall };

/// A first-order formula over the domain's predicates.
struct PddlFormula {
  FormulaKind kind = FormulaKind::kTrue;
  PddlAtom atom;                      ///< kAtom; kEquals uses atom.args[0..1]
  std::vector<PddlFormula> children;  ///< kNot (1), kAnd/kOr (n), kImply (2), kExists/kForall (1)
  std::vector<PddlVariable> vars;     ///< kExists/kForall
  SourceLoc loc;
};

/// The cost term of `(increase (total-cost) X)`: a constant or a static function application.
struct PddlCostExpr {
  int constant = 0;     ///< the value if function < 0
  int function = -1;    ///< index into PddlDomain::functions, or -1
  std::vector<PddlTerm> args;
  SourceLoc loc;
};

/// Kinds of effects.
enum class EffectKind { kAnd, kAdd, kDelete, kForall, kWhen, kIncrease };

/// An effect tree.
struct PddlEffect {
  EffectKind kind = EffectKind::kAnd;
  PddlAtom atom;                     ///< kAdd / kDelete
  std::vector<PddlEffect> children;  ///< kAnd (n), kForall (1), kWhen (1)
  std::vector<PddlVariable> vars;    ///< kForall
  PddlFormula condition;             ///< kWhen
  PddlCostExpr cost;                 ///< kIncrease
  SourceLoc loc;
};

/// A lifted action schema.
struct PddlAction {
  std::string name;
  std::vector<PddlVariable> params;  ///< slots 0..params.size()-1
  int num_slots = 0;                 ///< params plus every quantified variable
  PddlFormula precondition;
  PddlEffect effect;
  SourceLoc loc;
};

/// A predicate or function signature.
struct PddlSignature {
  std::string name;
  std::vector<int> arg_types;  ///< type indices
  SourceLoc loc;
};

/// A parsed domain.
struct PddlDomain {
  std::string file;  ///< name used in error messages
  std::string name;
  std::set<std::string> requirements;  ///< e.g. ":typing"
  std::vector<std::string> types;      ///< types[0] == "object"
  std::vector<int> type_parent;        ///< parent type index, -1 for "object"
  std::vector<std::pair<std::string, int>> constants;  ///< (name, type); object indices 0..k-1
  std::vector<PddlSignature> predicates;
  std::vector<PddlSignature> functions;
  std::vector<PddlAction> actions;
  bool has_total_cost = false;  ///< declares (total-cost)

  /// Index of a type / predicate / function / action by (lower-case) name, or -1.
  int TypeIndex(const std::string& name) const;
  int PredicateIndex(const std::string& name) const;
  int FunctionIndex(const std::string& name) const;
  int ActionIndex(const std::string& name) const;
  /// True if type `t` equals `super` or descends from it.
  bool IsSubtype(int t, int super) const;
};

/// A ground atom of the problem (init facts).
struct PddlGroundAtom {
  int predicate = -1;
  std::vector<int> args;  ///< object indices
  friend bool operator<(const PddlGroundAtom& a, const PddlGroundAtom& b) {
    return a.predicate != b.predicate ? a.predicate < b.predicate : a.args < b.args;
  }
  friend bool operator==(const PddlGroundAtom& a, const PddlGroundAtom& b) {
    return a.predicate == b.predicate && a.args == b.args;
  }
};

/// A parsed problem (its objects include the domain's constants, first).
struct PddlProblem {
  std::string file;
  std::string name;
  std::string domain_name;
  std::vector<std::pair<std::string, int>> objects;  ///< (name, type), constants first
  std::vector<PddlGroundAtom> init;                  ///< sorted, unique
  /// Values of the static numeric functions: (function, args) -> value.
  std::map<std::pair<int, std::vector<int>>, int> function_values;
  PddlFormula goal;
  int goal_num_slots = 0;
  bool minimize_total_cost = false;  ///< (:metric minimize (total-cost))

  /// Index of an object by (lower-case) name, or -1.
  int ObjectIndex(const std::string& name) const;
};

/// Parses a domain; `file` names the text in errors. Throws BadInput "file:line:col: ...".
PddlDomain ParseDomain(const std::string& text, const std::string& file);
/// Parses a problem of `domain`. Throws BadInput "file:line:col: ..." (also for a domain name mismatch).
PddlProblem ParseProblem(const std::string& text, const std::string& file, const PddlDomain& domain);

/// Writes an atom or a step as PDDL text, e.g. "(on o1 o2)".
std::string AtomText(const PddlDomain& domain, const PddlProblem& problem, int predicate, const std::vector<int>& args);

/// An equivalent encoding without quantifiers, disjunctions or implications in preconditions: every
/// object becomes a domain constant, every `exists`/`forall` (in preconditions and effects) is expanded
/// over the objects of its type; `:objects` of the problem is empty. Fast Downward translates this
/// without axioms, so that admissible heuristics such as LM-cut accept it.
struct ExpandedPddl {
  std::string domain;
  std::string problem;
};
ExpandedPddl WriteExpandedPddl(const PddlDomain& domain, const PddlProblem& problem);

}  // namespace declutter::pddl
