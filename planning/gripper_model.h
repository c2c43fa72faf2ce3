#pragma once
/// @file
/// The gripper's collision model for the predicates (docs/facts/thesis-implementation.md §3.1), built
/// from common/gripper_dimensions.h (models/gripper.json, the single source the MuJoCo model reads).

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "common/gripper_dimensions.h"
#include "planning/convex.h"

namespace declutter::planning {

/// One convex part of the gripper: an axis-aligned box in the gripper frame G.
struct GripperPart {
  std::string name;          ///< "finger_left" (+x), "finger_right" (-x), "palm" (the MuJoCo geoms are "gripper_<name>") or "wrist" (the arm's, above the palm)
  Eigen::AlignedBox3d box_G; ///< extent in G [m]
  ConvexSolid solid;         ///< FCL convex box, vertices in G
};

/// The gripper as four convex boxes (two fingers, the palm and the arm's wrist above it), open or
/// closed. Frame G: origin at
/// the centre of the fingertip plane (the TCP), z the approach direction (palm to fingertips), x the
/// closing axis, y the finger depth. The fingers span z in [-finger_length, 0], the palm
/// z in [-tcp_from_mount, -finger_length]; the palm is as wide as the open fingers' outer faces in
/// both shapes (it is one rigid part, as in the MuJoCo model; the thesis' model shrank it when
/// closed). The wrist is a box around the tool axis above the palm, z in [-tcp_from_mount -
/// wrist_envelope_height, -tcp_from_mount]; the forearm beyond it is not modelled. Built once, read only.
class GripperModel {
 public:
  /// Builds both shapes; throws BadInput if a dimension is not positive or closed >= open.
  explicit GripperModel(const GripperDimensions& dimensions);

  const GripperDimensions& dimensions() const { return dims_; }
  /// The open gripper's parts (fingers' inner faces opening_width apart).
  const std::vector<GripperPart>& open() const { return open_; }
  /// The closed gripper's parts (fingers' inner faces closed_width apart).
  const std::vector<GripperPart>& closed() const { return closed_; }
  /// Half the closed gripper's outer width along x: the pusher's half-thickness along a push [m].
  double closed_half_width_m() const { return 0.5 * dims_.closed_outer_width_m(); }

 private:
  GripperDimensions dims_;
  std::vector<GripperPart> open_;
  std::vector<GripperPart> closed_;
};

}  // namespace declutter::planning
