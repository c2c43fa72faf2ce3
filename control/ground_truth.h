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

/// The true state of one object.
struct TrueObject {
  ObjectId id;                                               ///< scene id
  Eigen::Isometry3d X_BO = Eigen::Isometry3d::Identity();    ///< body pose in B
  ObjectPlace place = ObjectPlace::kOnTable;
  bool upright = true;  ///< the body's z axis is within 30 deg of where it started (not toppled)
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
