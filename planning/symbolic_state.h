#pragma once
/// @file
/// The symbolic state of one frame (thesis §3.3, §4.2): objects with stable ids, the facts with the
/// check behind each, push costs, and each object's grasp and push geometry; converted to a
/// TableClearingProblem whose :init the PDDL writer prints.

#include <string>
#include <vector>

#include "perception/tabletop_scene.h"
#include "planning/convex.h"
#include "planning/gripper_model.h"
#include "planning/object_geometry.h"
#include "planning/predicates.h"
#include "planning/table_problem.h"

namespace declutter::planning {

/// A fact of the initial state and the check that produced it.
struct Fact {
  GroundAtom atom;     ///< e.g. {"block_dir", {"o1", "o2", "dir3"}}
  std::string reason;  ///< which check fired, with its numbers
};

/// One object of the state.
struct SymbolicObject {
  ObjectId id;            ///< perception::TabletopObject::id
  std::string name;       ///< PDDL name "o<id>"
  ObjectGeometry geometry;
};

/// The symbolic state of one frame.
struct SymbolicState {
  std::vector<SymbolicObject> objects;  ///< in scene order
  std::vector<Fact> facts;              ///< on, block_grasp, block_dir (sorted by atom)
  std::vector<std::string> notes;       ///< checks that produced no fact worth printing (grasp/push summaries)
  QueryStats stats;                     ///< FCL queries and hulls built for this state

  /// True if `atom` is one of the facts.
  bool Holds(const GroundAtom& atom) const { return Find(atom) != nullptr; }
  /// The fact equal to `atom`, or nullptr.
  const Fact* Find(const GroundAtom& atom) const;
  /// The object named `name` ("o<id>"), or nullptr.
  const SymbolicObject* FindObject(const std::string& name) const;
};

/// PDDL object name of an id: "o<id>".
std::string ObjectName(ObjectId id);

/// Computes the state of `scene`: frame geometry, push lengths and costs, and every predicate over
/// every ordered pair. Throws BadInput on invalid or duplicate ids.
SymbolicState ComputeSymbolicState(const perception::TabletopScene& scene, const GripperModel& gripper,
                                   const PredicateConfig& config);

/// The planning problem of `state`: objects, facts, push costs; the goal asks every object removed
/// except those that can never be grasped (self-blocked grasp).
TableClearingProblem ToProblem(const SymbolicState& state, const std::string& name = "table_clearing");

/// A human-readable listing: per object its grasp and pushes, then every fact with its reason.
std::string FormatState(const SymbolicState& state);

}  // namespace declutter::planning
