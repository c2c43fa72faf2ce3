#pragma once
/// @file
/// What a simulator knows and a real robot does not: the true state of the objects. The executor
/// uses it only for metrics (removed, dropped, disturbances) and for the `ground-truth` perception
/// mode; it never steers the arm from it. SimBackend's world provides one (sim/sim_ground_truth.h);
/// a real robot has none (the executor then records no ground-truth metrics).

#include <Eigen/Geometry>

#include <vector>

#include "common/ids.h"
#include "perception/tabletop_scene.h"

namespace declutter::control {

/// Where a true object is.
enum class ObjectPlace {
  kOnTable,    ///< resting on the table or on another object on the table
  kInBin,      ///< inside the bin
  kOffTable,   ///< anywhere else (fell to the floor, held in the gripper, lost)
};

/// An object is toppled when its body z axis has turned more than this from where it was at the
/// start of the episode (45 deg): the one threshold of the `toppled` metric and of
/// TrueObject::upright.
constexpr double kToppledTiltRad = 0.7853981633974483;

/// The true state of one object.
struct TrueObject {
  ObjectId id;                                               ///< scene id
  Eigen::Isometry3d X_BO = Eigen::Isometry3d::Identity();    ///< body pose in B
  ObjectPlace place = ObjectPlace::kOnTable;
  bool upright = true;     ///< the body's z axis is within kToppledTiltRad of where it started (not toppled)
  bool removable = true;   ///< at the start of the episode its narrow side fitted the gripper (sim::IsRemovable)
};

/// Read access to the simulator's true object states.
class GroundTruth {
 public:
  virtual ~GroundTruth() = default;
  /// Every scene object, in scene order.
  virtual std::vector<TrueObject> Objects() const = 0;
  /// The objects still on the table as a TabletopScene built from their true shapes (ids = scene ids).
  virtual perception::TabletopScene Tabletop() const = 0;
  /// Simulated time [s].
  virtual double sim_time_s() const = 0;
};

}  // namespace declutter::control
