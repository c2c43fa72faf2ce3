#pragma once
/// @file
/// Per-object geometry for the symbolic state (thesis §3.3 and §4.2; docs/facts/thesis-implementation.md
/// §2.2-2.5): push directions, the grasp pose and its pre-grasp, the push start pose per direction,
/// and the push length rules.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "common/ids.h"
#include "perception/tabletop_scene.h"
#include "planning/gripper_model.h"

namespace declutter::planning {

/// How the push length along a direction is chosen.
enum class PushLengthRule {
  kUntilGraspable,  ///< smallest step after which the object's grasp and the grasps it blocked are clear (thesis' final rule, extended)
  kFixedMultiple,   ///< push_fixed_multiple times the object's extent along the push (thesis' Dogar mode)
};
/// The rules' names in configs.
inline const EnumNames<PushLengthRule>& ConfigEnumNames(PushLengthRule) {
  static const EnumNames<PushLengthRule> k = {{PushLengthRule::kUntilGraspable, "until_graspable"},
                                              {PushLengthRule::kFixedMultiple, "fixed_multiple"}};
  return k;
}

/// The fields of ObjectGeometryConfig (common/config_fields.h). Defaults: the thesis' launch files
/// (facts §2.0).
#define DECLUTTER_OBJECT_GEOMETRY_CONFIG_FIELDS(FIELD)                                                                 \
  FIELD(double, grasp_depth_below_top_m, 0.0225, NonNegative(), "TCP below the object's top (half the finger length)") \
  FIELD(double, grasp_min_tcp_height_m, 0.01, NonNegative(), "lowest TCP height above the table for a grasp")          \
  FIELD(double, pregrasp_distance_m, 0.10, Positive(), "pre-grasp offset back along the approach axis")                \
  /* Graspable only if the closing extent <= opening - margin. Calibrated (README "Grasp width"): the                  \
     perceived closing extent runs 0.2-2.8 mm (median) over the truth, and the simulated fingers hold                  \
     boxes up to 2 mm narrower than the opening at their perceived pose anywhere on the table, so the                  \
     perception's own overestimate is the margin and none is added (the thesis' 1 cm rejected its                      \
     own 6 cm boxes, measured at 6.0-6.3 cm). */                                                                       \
  FIELD(double, grasp_width_margin_m, 0.0, InRangeBelowHigh(-0.05, 0.05),                                              \
        "graspable only if the closing extent <= opening - this (negative: accept wider extents)")                     \
  FIELD(double, min_pinch_depth_m, 0.01, NonNegative(), "graspable only if the fingers overlap the object this much")  \
  FIELD(double, push_gap_m, 0.03, NonNegative(), "gap between the pusher and the object at the push start")            \
  FIELD(double, push_min_gap_m, 0.01, NonNegative(),                                                                   \
        "smallest such gap (<= push_gap_m), taken where a neighbour behind blocks the pusher at push_gap_m")           \
  FIELD(bool, push_across, true, Any(),                                                                                \
        "the pusher may also stand with its closed fingers side by side across the push")                              \
  FIELD(double, push_wrist_clearance_m, 0.01, NonNegative(),                                                           \
        "fingers across the push: the tool plate at least this far above the object's top")                            \
  FIELD(double, push_topple_friction, 1.0, Positive(),                                                                 \
        "friction assumed when judging whether a push tips its object over")                                           \
  FIELD(double, push_cover_depth_m, 0.045, NonNegative(), "fingertips this far below the object's top when pushing")   \
  FIELD(double, push_min_tcp_height_m, 0.015, NonNegative(), "lowest fingertip height above the table when pushing")   \
  FIELD(double, push_step_m, 0.03, AtLeast(1e-3), "step of the push-length search (largest step)")                     \
  FIELD(double, push_max_offset_m, 0.02, InRange(0, 0.05), "largest sideways offset of the pusher from the push line") \
  FIELD(double, grasp_max_slide_m, 0.02, InRange(0, 0.05),                                                             \
        "alternative grasps: largest slide along the fingers' depth")                                                  \
  FIELD(double, push_limit_m, 0.6, InRangeAboveLow(0, 5), "longest push (at most 10000 push_step_m)")                  \
  FIELD(PushLengthRule, push_length_rule, PushLengthRule::kUntilGraspable, Any(), "how the push length is chosen")     \
  FIELD(double, push_fixed_multiple, 1.0, Positive(),                                                                  \
        "fixed_multiple: push length = multiple x extent along the push")                                              \
  FIELD(double, push_table_margin_m, 0.0, NonNegative(),                                                               \
        "the pushed object's footprint must end this far inside the table hull")                                       \
  FIELD(double, pca_min_anisotropy, 0.1, InRangeBelowHigh(0, 1),                                                       \
        "(l1 - l2) / l1 of the 2-D PCA below this: axes from the min-area rectangle")                                  \
  FIELD(double, round_fill_ratio, 0.9, InRange(0, 1),                                                                  \
        "footprint area / min-area rectangle below this (and isotropic): round top")

/// Parameters of the grasp and push geometry (JSON "geometry" of the predicate config).
struct ObjectGeometryConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_OBJECT_GEOMETRY_CONFIG_FIELDS)
  /// push_min_gap_m <= push_gap_m; push_limit_m / push_step_m <= 10000.
  static void CheckRelations(const ObjectGeometryConfig& c, const ConfigPath& where);
};

/// The table plane with an in-plane 2-D frame: e1 is the base x axis projected on the plane (y if x
/// is nearly normal to it), e2 = n x e1.
struct TableFrame {
  explicit TableFrame(const perception::TablePlane& plane);
  Eigen::Vector3d normal_B, e1_B, e2_B;
  double offset_m = 0;
  /// Height of p above the table [m].
  double Height(const Eigen::Vector3d& p_B) const { return normal_B.dot(p_B) + offset_m; }
  /// In-plane coordinates of p.
  Eigen::Vector2d To2d(const Eigen::Vector3d& p_B) const { return {e1_B.dot(p_B), e2_B.dot(p_B)}; }
  /// The point with in-plane coordinates uv at height h.
  Eigen::Vector3d To3d(const Eigen::Vector2d& uv, double h) const {
    return uv.x() * e1_B + uv.y() * e2_B + (h - offset_m) * normal_B;
  }
  /// In-plane direction (2-D) to B.
  Eigen::Vector3d Dir3d(const Eigen::Vector2d& d) const { return d.x() * e1_B + d.y() * e2_B; }
};

/// The object's frame on the table: push directions, extents and footprint.
struct ObjectFrame {
  /// dir1..dir4 (unit, in the table plane): dir1 the first principal axis, dir2 = -dir1,
  /// dir3 = n x dir1, dir4 = -dir3.
  std::array<Eigen::Vector3d, 4> directions_B;
  std::string direction_rule;         ///< "pca", "min_area_rectangle" (square top) or "round_default"
  Eigen::Vector3d center_B;           ///< centre of the bounding rectangle (dir1, dir3), on the table plane
  Eigen::Vector2d extents_m;          ///< extents along dir1 and dir3 [m]
  double top_height_m = 0;            ///< highest point above the table [m]
  double bottom_height_m = 0;         ///< lowest measured point above the table [m]
  std::vector<Eigen::Vector2d> footprint;  ///< table projection: convex polygon in TableFrame 2-D coordinates, CCW
  double footprint_area_m2 = 0;       ///< its area
  /// Extent along direction k (0..3) [m].
  double ExtentAlong(int k) const { return k < 2 ? extents_m.x() : extents_m.y(); }
};

/// The grasp: approach from above along -n, fingers closing across the narrower horizontal extent.
struct GraspGeometry {
  bool graspable = false;              ///< false: too wide or too low (reason says which)
  std::string reason;                  ///< why not graspable, or how the pose was chosen
  Eigen::Isometry3d X_BG = Eigen::Isometry3d::Identity();           ///< gripper frame at the grasp
  Eigen::Isometry3d X_BG_pregrasp = Eigen::Isometry3d::Identity();  ///< pregrasp_distance back along the approach
  double closing_extent_m = 0;         ///< object extent along the closing axis [m]
};

/// A push along one direction.
struct PushGeometry {
  Eigen::Vector3d direction_B = Eigen::Vector3d::UnitX();        ///< unit push direction
  Eigen::Isometry3d X_BG_start = Eigen::Isometry3d::Identity();  ///< closed gripper at the push start (x_G = direction)
  Eigen::Isometry3d X_BG_end = Eigen::Isometry3d::Identity();    ///< closed gripper at the end (start + (gap + length) dir)
  double gap_m = 0.03;                 ///< pusher to object at the start [m] (push_gap_m; the predicates may take less)
  double length_m = 0;                 ///< object travel [m]
  std::string length_reason;           ///< how the length was chosen
  bool off_table = false;              ///< the object would end (partly) off the table hull
  double lateral_offset_m = 0;         ///< pusher offset from the push line, along n x direction [m] (set by the predicates)
  bool across = false;                 ///< the closed fingers stand side by side across the push (x_G across it, y_G along it)
  bool tips_over = false;              ///< the fingertips push higher than the object's depth allows (set by the predicates)
  double clearance_m = 0;              ///< gripper at the start to the nearest other object [m] (set by the predicates)
  int cost = 1;                        ///< the push cost (set by the predicates)
};

/// Everything the planner and the executor need about one object.
struct ObjectGeometry {
  ObjectId id;
  ObjectFrame frame;
  GraspGeometry grasp;
  std::array<PushGeometry, 4> push;   ///< dir1..dir4
};

/// The object's push directions, extents and footprint. Directions come from the 2-D PCA of its
/// points projected on the table, taken as the area moments of their convex footprint (uniform
/// density: unevenly sampled side faces do not tilt the axes; the thesis used the top face's points); for near-isotropic point sets
/// from the minimum-area bounding rectangle of the footprint (square tops), or the table's e1 axis
/// (round tops). dir1 is the longer rectangle side (the one nearer e1 for squares), signed so that
/// it lies within 90 degrees of the direction 30 degrees from e1 towards e2: the choice is
/// deterministic and stable under small noise for axis-aligned and diagonal objects. Throws BadInput if the object has neither points nor hull.
ObjectFrame ComputeObjectFrame(const perception::TabletopObject& object, const TableFrame& table,
                               const ObjectGeometryConfig& config);
/// The grasp pose (TCP grasp_depth_below_top under the top, at least grasp_min_tcp_height above
/// the table) and pre-grasp; not graspable when the closing extent exceeds opening - margin or the
/// fingers would overlap the object by less than min_pinch_depth.
GraspGeometry ComputeGrasp(const ObjectFrame& frame, const TableFrame& table, const GripperModel& gripper,
                           const ObjectGeometryConfig& config);
/// The push start along direction k (0..3): closed gripper, vertical, x_G along the push, behind the
/// object by half its extent + the gripper's half width + gap_m (push_gap when negative); fingertips push_cover_depth
/// below the top but at least push_min_tcp_height above the table. Length 0, end = start + gap.
PushGeometry ComputePushStart(const ObjectFrame& frame, int k, const TableFrame& table, const GripperModel& gripper,
                              const ObjectGeometryConfig& config, double gap_m = -1);
/// Other graspable poses of the object than ComputeGrasp's, for when a neighbour blocks that one:
/// closing across the other rectangle side where it fits too; four more yaws for round tops; and
/// each slid along the fingers' depth by up to grasp_max_slide (no more than half the difference
/// between the finger depth and the object, so the fingers still cover the whole narrower of the two).
std::vector<GraspGeometry> AlternativeGrasps(const ObjectFrame& frame, const TableFrame& table,
                                             const GripperModel& gripper, const ObjectGeometryConfig& config);
/// Sets the push length (and the gripper end pose) to `length_m` with its reason.
void SetPushLength(double length_m, const std::string& reason, const ObjectGeometryConfig& config, PushGeometry* push);

/// Outcome of a push-length search.
struct PushLengthChoice {
  double length_m = 0;
  bool off_table = false;  ///< the search reached a length at which the object leaves the table
  std::string reason;
};
/// Push length by `config.push_length_rule`. kUntilGraspable: the smallest s > 0 in steps of at most
/// push_step up to push_limit with clear_after(s) (the predicates pass: the object's own grasp is
/// clear, and so are the grasps it blocked); push_limit if none. kFixedMultiple:
/// push_fixed_multiple x the extent along the push. Either way, the first step at which
/// on_table_after(s) fails marks the push off the table. Both callbacks are called at most
/// ceil(push_limit / push_step) times.
PushLengthChoice ChoosePushLength(const ObjectFrame& frame, int k, const ObjectGeometryConfig& config,
                                  const std::function<bool(double)>& clear_after,
                                  const std::function<bool(double)>& on_table_after);

}  // namespace declutter::planning
