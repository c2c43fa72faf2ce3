#pragma once
/// @file
/// The geometric predicates of the table-clearing domain (thesis §3.3, §4.2;
/// docs/facts/thesis-implementation.md §2.3-2.5 and the bugs of §6 they avoid):
/// - `(on o1 o2)`: overlap of the table projections as a fraction of o1's projected area plus a
///   height test (no raw point counts, B6);
/// - `(block_grasp o1 o2)`: the open gripper at o2's grasp pose, or on its straight approach from
///   the pre-grasp, comes within grasp_clearance of o1's hull (or collides);
/// - `(block_dir o1 o2 dK)`: pushing o2 along dK is impeded by o1: o2's hull swept continuously
///   (the hull of its start and end positions, B2) drives deeper into o1 than it already is (so
///   touching objects do not block a push that moves them apart or along their contact, B1), or the
///   closed gripper at the push start, on its descent from push_descent_height above, or along its
///   straight path collides with o1 (B3, B4). `(block_dir o o dK)` (a self-block) says the push
///   would leave o (partly) off the table hull (B5);
/// - `(block_grasp o o)` (a self-block) says o cannot be grasped at all (too wide or too low, B11);
/// - push costs from the clearance of the closed gripper at the push start (B3).
/// All collision tests are FCL convex-convex signed distances on solids built once per frame (B12).

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

#include "perception/tabletop_scene.h"
#include "planning/convex.h"
#include "planning/gripper_model.h"
#include "planning/object_geometry.h"

namespace declutter::planning {

/// The fields of PredicateConfig (common/config_fields.h). Defaults: facts §2.0 where the thesis had a value.
#define DECLUTTER_PREDICATE_CONFIG_FIELDS(FIELD)                                                                       \
  FIELD(ObjectGeometryConfig, geometry, {}, Any(), "grasp and push geometry")                                          \
  FIELD(double, grasp_clearance_m, 0.02, NonNegative(),                                                                \
        "open gripper closer than this to another object blocks the grasp")                                            \
  FIELD(double, contact_tolerance_m, 0.003, NonNegative(),                                                             \
        "push sweep and pusher path must penetrate this much deeper than the object at the start to block")            \
  FIELD(double, push_descent_height_m, 0.20, NonNegative(), "the pusher descends from this far above the push start")  \
  FIELD(double, on_min_overlap_fraction, 0.3, InRangeAboveLow(0, 1),                                                   \
        "on(o1, o2): overlap >= this fraction of o1's projected area")                                                 \
  FIELD(double, on_height_tolerance_m, 0.02, NonNegative(), "on(o1, o2): o1's lowest point >= o2's top - this")        \
  FIELD(double, on_min_height_step_m, 0.01, NonNegative(), "on(o1, o2): o1's top >= o2's top + this")                  \
  FIELD(double, cost_free_clearance_m, 0.05, NonNegative(), "push cost 1 at or beyond this clearance")                 \
  FIELD(double, cost_gain_per_m, 100.0, NonNegative(),                                                                 \
        "push cost ceil(exp(gain (free - d))) below it (gain x free clearance <= 20)")                                 \
  FIELD(int, tip_over_cost, 100, InRange(0, 1000), "added to the cost of a push that may tip its object over")

/// Parameters of the predicates and costs (JSON "predicates" of the executor config).
struct PredicateConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_PREDICATE_CONFIG_FIELDS)
  /// cost_gain_per_m x cost_free_clearance_m <= 20 (push costs stay representable).
  static void CheckRelations(const PredicateConfig& c, const ConfigPath& where);
};

/// The push cost for clearance d [m]: 1 if d >= free, else ceil(exp(gain (free - max(d, 0)))).
int PushCost(double clearance_m, const PredicateConfig& config);

/// One frame's geometry, built once and read by every predicate: the table, each object's hull as
/// an FCL solid, its frame, grasp and push starts, and the swept open gripper of its grasp approach.
struct FrameGeometry {
  explicit FrameGeometry(const perception::TablePlane& plane) : table(plane) {}
  TableFrame table;
  std::vector<Eigen::Vector2d> table_polygon;   ///< table hull in TableFrame 2-D coordinates, CCW (empty: unknown)
  std::vector<ObjectGeometry> objects;          ///< per object (scene order); push lengths set by ComputePushLengths
  std::vector<ConvexSolid> hulls;               ///< per object, in B
  /// Per open-gripper part, in G: the part swept along its approach from the pre-grasp (a box
  /// extended back along -z_G); placed at an object's grasp pose it covers pose and approach.
  std::vector<ConvexSolid> grasp_approach_G;
  /// Per closed-gripper part, in G: the part swept down from push_descent_height above (-z_G).
  std::vector<ConvexSolid> push_descent_G;
  QueryStats stats;                             ///< queries made so far
};

/// Builds the frame geometry (hulls, frames, grasps, push starts). Throws BadInput on duplicate
/// or invalid ids, or an object without points and hull.
FrameGeometry BuildFrameGeometry(const perception::TabletopScene& scene, const GripperModel& gripper,
                                 const PredicateConfig& config);

/// A predicate's verdict and the check that decided it.
struct Verdict {
  bool holds = false;
  std::string reason;
};

/// on(upper, lower) for objects i and j of `frame`.
Verdict OnPredicate(const FrameGeometry& frame, int upper, int lower, const PredicateConfig& config);
/// block_grasp(blocker, target): the open gripper's approach to `target` vs `blocker`'s hull. When
/// `blocker_supports_target` (on(target, blocker) holds) only a collision blocks: the fingers reach
/// down towards the supporting object by design, so the clearance does not apply to it.
Verdict BlockGraspPredicate(FrameGeometry* frame, const GripperModel& gripper, int blocker, int target,
                            bool blocker_supports_target, const PredicateConfig& config);
/// Where a neighbour blocks an object's grasp, takes the first of its AlternativeGrasps that a
/// neighbour does not block, else the one that comes closest to free (called by BuildFrameGeometry).
void ChooseGrasps(FrameGeometry* frame, const GripperModel& gripper, const PredicateConfig& config);
/// Sets the push length (config rule), the off-table flag, the clearance and the cost of each push of
/// object j. With the until-graspable rule a push is as long as it takes to clear j's own grasp and
/// the grasps j blocks; `frees_pushes(k, s)`, where given, must hold too (ComputeSymbolicState asks
/// a too-wide object that blocks no grasp to free the pushes it blocks).
void ComputePushes(FrameGeometry* frame, const GripperModel& gripper, int j, const PredicateConfig& config,
                   const std::function<bool(int k, double s)>& frees_pushes = {});

/// Swept solids of one push, built once and shared by the checks against every other object.
struct PushSweeps {
  ConvexSolid object;                   ///< the pushed hull's start-to-end hull, in B
  std::vector<ConvexSolid> path_G;      ///< per closed-gripper part, in G: swept from start to end (+x_G), placed at the start
};
/// Builds the sweeps of push k of object j (after ComputePushes).
PushSweeps BuildPushSweeps(FrameGeometry* frame, const GripperModel& gripper, int j, int k,
                           const PredicateConfig& config);
/// block_dir(blocker, pushed, k) given the push's sweeps; `X_blocker` moves the blocker's hull (to
/// ask whether a push of the blocker would free the push).
Verdict BlockDirPredicate(FrameGeometry* frame, const GripperModel& gripper, const PushSweeps& sweeps, int blocker,
                          int pushed, int k, const PredicateConfig& config,
                          const Eigen::Isometry3d& X_blocker = Eigen::Isometry3d::Identity());

}  // namespace declutter::planning
