#pragma once
/// @file
/// A ground table-clearing problem: the objects, the initial facts, the push costs and the goal, as
/// the symbolic state (planning/symbolic_state.h) produces it and the PDDL problem writer and the
/// planners consume it. The domain is planning/domains/table_clearing.pddl.

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace declutter::planning {

/// Push directions of the domain: dir1/dir2 along +/- the first principal axis, dir3/dir4 along +/-
/// the in-plane orthogonal axis (thesis §3.3).
inline const std::vector<std::string>& DirectionNames() {
  static const std::vector<std::string> kNames = {"dir1", "dir2", "dir3", "dir4"};
  return kNames;
}

/// A ground atom, e.g. {"block_dir", {"o1", "o2", "dir3"}}.
struct GroundAtom {
  std::string predicate;
  std::vector<std::string> args;
  friend bool operator==(const GroundAtom& a, const GroundAtom& b) {
    return a.predicate == b.predicate && a.args == b.args;
  }
  friend bool operator<(const GroundAtom& a, const GroundAtom& b) {
    return a.predicate != b.predicate ? a.predicate < b.predicate : a.args < b.args;
  }
};

/// A table-clearing planning problem over the table_clearing domain.
struct TableClearingProblem {
  std::string name = "table_clearing";   ///< PDDL problem name
  std::vector<std::string> objects;      ///< object names (type obj), e.g. "o0", "o3"
  std::vector<GroundAtom> init;          ///< on, block_grasp, block_dir, ik_unfeasible_* facts
  /// Cost of pushing object o along direction d: push_cost[{o, d}] (>= 1). Missing entries cost 1.
  std::map<std::pair<std::string, std::string>, int> push_cost;
  /// Objects that must end removed; the others (proven unreachable) are left out of the goal.
  std::vector<std::string> goal_removed;
};

/// The PDDL problem text of `problem` for the table_clearing domain: objects, the direction
/// constants, the init facts with `(= (push-cost o d) c)` and `(= (total-cost) 0)`, the goal
/// `(and (removed o) ...)`, and `(:metric minimize (total-cost))`.
std::string WriteProblemPddl(const TableClearingProblem& problem);

}  // namespace declutter::planning
