#pragma once
/// @file
/// The thesis' known failure (§3.4): a memoryless replanner can push one object back and forth for
/// ever. PushLoopGuard remembers, per object, where each push since the last grasp started and in
/// which direction it went. An object seen back within a return distance of an earlier push's start
/// has gone round a cycle: that push's direction is forbidden for it (the executor turns forbidden
/// directions into ik_unfeasible_dir facts) until the next grasp, and the break is counted.

#include <Eigen/Core>

#include <cmath>
#include <map>
#include <vector>

#include "common/ids.h"

namespace declutter::control {

class PushLoopGuard {
 public:
  /// `return_distance_m`: how near (in the table plane) an earlier push's start counts as back.
  /// `forbid_angle_rad`: push directions within this angle of a forbidden one are forbidden too.
  explicit PushLoopGuard(double return_distance_m = 0.03, double forbid_angle_rad = 0.5236)
      : return_distance_m_(return_distance_m), cos_forbid_(std::cos(forbid_angle_rad)) {}

  /// Object `id`, seen at `from_B`, is pushed along `direction_B`.
  void NotePush(ObjectId id, const Eigen::Vector3d& from_B, const Eigen::Vector3d& direction_B);
  /// A grasp changes the table: every memory and every forbidden direction is dropped.
  void NoteGrasp();
  /// Object `id` is seen at `centroid_B`: the directions of the earlier pushes it has come back to
  /// (it must have been pushed at least twice), now forbidden; each is counted as one break.
  std::vector<Eigen::Vector3d> Check(ObjectId id, const Eigen::Vector3d& centroid_B);
  /// True if pushing object `id` along `direction_B` is forbidden.
  bool Forbidden(ObjectId id, const Eigen::Vector3d& direction_B) const;
  /// Loops broken so far.
  int breaks() const { return breaks_; }

 private:
  struct Push {
    Eigen::Vector3d from_B;
    Eigen::Vector3d direction_B;
  };
  double return_distance_m_;
  double cos_forbid_;
  std::map<ObjectId, std::vector<Push>> pushes_;
  std::map<ObjectId, std::vector<Eigen::Vector3d>> forbidden_;
  int breaks_ = 0;
};

}  // namespace declutter::control
