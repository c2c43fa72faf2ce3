#pragma once
/// @file
/// The simulator's ground truth for the executor (control/ground_truth.h): where every scene object
/// really is, and the objects still on the table as a TabletopScene of their true shapes.

#include <vector>

#include "control/ground_truth.h"
#include "sim/ground_truth.h"
#include "sim/world.h"

namespace declutter::sim {

/// Ground truth read from a SimWorld (which must outlive it).
class SimGroundTruth : public control::GroundTruth {
 public:
  /// Remembers each object's initial orientation (for the toppled test) and whether it is
  /// removable (sim::IsRemovable in its initial pose, with the world's gripper).
  explicit SimGroundTruth(const SimWorld* world, GroundTruthConfig config = {});

  std::vector<control::TrueObject> Objects() const override;
  perception::TabletopScene Tabletop() const override;
  double sim_time_s() const override;

  /// Where an object at `X_BO` is: in the bin, on the table (above its top, inside its outline), or off it.
  control::ObjectPlace PlaceOf(const Eigen::Isometry3d& X_BO) const;

 private:
  const SimWorld* world_;
  GroundTruthConfig config_;
  std::vector<Eigen::Matrix3d> R_start_;
  std::vector<bool> removable_;
};

}  // namespace declutter::sim
