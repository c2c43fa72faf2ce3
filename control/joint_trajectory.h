#pragma once
/// @file
/// Joint-space types shared by the motion layer and the backends.

#include <Eigen/Core>

#include <vector>

namespace declutter::control {

/// Number of arm joints of the WAM.
inline constexpr int kNumJoints = 7;
/// Joint positions [rad] (or velocities [rad/s]) of the 7 arm joints, J1 first.
using JointVector = Eigen::Matrix<double, kNumJoints, 1>;

/// A time-parameterised joint trajectory. Samples are strictly increasing in time, the first at
/// t = 0; positions between samples are interpolated by the backend (cubic Hermite with the given
/// velocities).
struct JointTrajectory {
  std::vector<double> time_s;          ///< sample times [s], time_s[0] == 0
  std::vector<JointVector> position;   ///< q at each sample [rad]
  std::vector<JointVector> velocity;   ///< dq/dt at each sample [rad/s]

  bool empty() const { return time_s.empty(); }
  std::size_t size() const { return time_s.size(); }
  double duration_s() const { return time_s.empty() ? 0.0 : time_s.back(); }
};

}  // namespace declutter::control
