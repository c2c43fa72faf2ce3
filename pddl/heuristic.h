#pragma once
/// @file
/// Delete-relaxation heuristics on the ground task: h^max, h^add, h^FF and LM-cut.
///
/// Negative conditions are compiled into positive "not-p" facts of the relaxed task (true where p is
/// false; achieved by every delete of p), so the relaxation keeps the information that a blocker must
/// be removed before an object can be grasped. In the table-clearing domain every action only deletes
/// blocking facts, so this compiled relaxation is almost exact.
///
/// Conditional effects: h^max, h^add and h^FF treat an effect with condition c of operator o as a
/// relaxed operator with precondition pre(o) ∪ c and cost cost(o) (exact for h^max). LM-cut drops the
/// conditions (every conditional effect becomes an unconditional add of o): in a delete-free task this
/// only adds facts, so LM-cut stays admissible, though less informed. After grounding the
/// table-clearing domain has no conditional effect left (its `(when p (not p))` are plain deletes).
///
/// References: Bonet & Geffner, "Planning as heuristic search", AIJ 2001 (h^max, h^add);
/// Hoffmann & Nebel, "The FF planning system", JAIR 2001 (h^FF); Helmert & Domshlak, "Landmarks,
/// critical paths and abstractions: what's the difference anyway?", ICAPS 2009 (LM-cut).

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pddl/grounder.h"

namespace declutter::pddl {

/// One word of a packed state: bit i of the state is atom i.
using StateWord = std::uint64_t;

/// True if atom `atom` holds in the packed state `s`.
inline bool Holds(const StateWord* s, int atom) { return (s[atom >> 6] >> (atom & 63)) & 1u; }

/// Heuristics by name.
enum class HeuristicKind { kBlind, kMax, kAdd, kFF, kLmCut };

/// Name of a heuristic ("blind", "hmax", "hadd", "ff", "lmcut").
const char* ToString(HeuristicKind kind);

/// A state evaluator. Not thread-safe (keeps scratch buffers).
class Heuristic {
 public:
  /// Value of a dead end (no relaxed plan).
  static constexpr int kInfinity = std::numeric_limits<int>::max();
  virtual ~Heuristic() = default;
  /// Estimated cost to the goal from packed state `s`, or kInfinity.
  virtual int Evaluate(const StateWord* s) = 0;
  /// True if the estimate never exceeds the optimal cost (h^max, LM-cut, blind).
  virtual bool admissible() const = 0;
};

/// The heuristic `kind` for `task` (which must outlive it).
std::unique_ptr<Heuristic> MakeHeuristic(HeuristicKind kind, const GroundTask& task);

}  // namespace declutter::pddl
