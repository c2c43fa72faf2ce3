#pragma once
/// @file
/// Geometric facts of a scene in its MuJoCo world, computed with MuJoCo's own collision detection
/// on the compiled world at the world's current state: interpenetrations (for load-time
/// validation), what each object rests on, and nearest-neighbour gaps (for `declutter scene check`).
/// Free functions over a SimWorld; none of them changes it.

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

#include "common/gripper_dimensions.h"
#include "sim/scene.h"
#include "sim/world.h"

namespace declutter::sim {

/// One contact between a scene object and something else.
struct ObjectContact {
  int index_a = -1;          ///< scene index of the object
  int index_b = -1;          ///< scene index of the other object, or -1 if it is not an object
  std::string other;         ///< MuJoCo geom name of the other thing ("object_5", "table_top", "bin_floor", ...)
  double distance_m = 0.0;   ///< signed surface distance: negative = penetration depth
  Eigen::Vector3d normal_B = Eigen::Vector3d::UnitZ();  ///< contact normal, pointing from b to a
};

/// Every contact of an object with anything within `margin_m` (>= 0), deduplicated to the smallest
/// distance per pair (object-object pairs once, index_a < index_b).
std::vector<ObjectContact> ObjectContacts(const SimWorld& world, double margin_m);

/// Pairs that interpenetrate deeper than `tolerance_m`, deepest first.
std::vector<ObjectContact> FindInterpenetrations(const SimWorld& world, double tolerance_m);

/// What an object rests on.
struct Support {
  bool on_table = false;          ///< touches the table top from above
  bool in_bin = false;            ///< touches a bin geom
  std::vector<int> on_objects;    ///< scene indices of objects it rests on (it is above them), ascending
  bool supported() const { return on_table || in_bin || !on_objects.empty(); }
};

/// For each object (scene order): what it rests on, from contacts within `contact_margin_m` whose
/// normal is within 60 degrees of vertical and that have the object above.
std::vector<Support> FindSupports(const SimWorld& world, double contact_margin_m = 0.002);

/// Nearest other object and the gap between their surfaces.
struct Neighbour {
  int index = -1;                                             ///< scene index; -1 if none within range
  double gap_m = std::numeric_limits<double>::infinity();     ///< surface distance (negative: penetration)
};

/// For each object, its nearest neighbour within `range_m` (MuJoCo contact distances with a margin
/// of range_m; exact for boxes, MuJoCo's convex-collider estimate for cylinders).
std::vector<Neighbour> NearestNeighbours(const SimWorld& world, double range_m = 0.10);

/// Signed distance between the objects' oriented bounding boxes (a cylinder's is r x r x h/2 half
/// extents in its body frame): exact penetration depth when negative; a lower bound of the gap
/// (exact face to face) when positive. Boxes: their true distance in those cases.
double BoundingBoxGap(const SceneObject& a, const SceneObject& b);

/// Height of the lowest point of the object in B (exact for boxes and cylinders).
double LowestPointZ(const SceneObject& object);
/// Half extents of the object's axis-aligned bounding box in B.
Eigen::Vector3d AabbHalfExtents(const SceneObject& object);

/// The object's narrowest horizontal extent in its current pose: the minimum width of its shadow on
/// the table plane (exact for boxes and cylinders in any orientation). For an upright box the shorter
/// of its two horizontal sides, for an upright cylinder its diameter, for a box lying on its side the
/// shorter side of the face it rests on.
double NarrowHorizontalSideM(const SceneObject& object);

/// Whether a two-finger grasp from above can physically hold the object: its narrow horizontal side
/// fits the gripper's opening with the clearance the fingers need
/// (`NarrowHorizontalSideM <= opening_width_m - grasp_fit_clearance_m`, models/gripper.json). Ground
/// truth from the geometry alone, never from perception: the denominator of "removable objects removed".
bool IsRemovable(const SceneObject& object, const GripperDimensions& gripper);

}  // namespace declutter::sim
