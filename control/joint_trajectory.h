#pragma once
/// @file
/// Joint-space types shared by the motion layer and the backends.

#include <Eigen/Core>

#include <algorithm>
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

/// The reference of `trajectory` at time t [s] (clamped to [0, duration]): cubic Hermite interpolation
/// between the samples' positions and velocities, the interpolation every backend tracks. Header-only
/// so that backends outside the control library (sim/) use the same one. Requires a non-empty
/// trajectory with as many positions and velocities as times.
inline void TrajectoryReference(const JointTrajectory& trajectory, double t_s, JointVector* q, JointVector* dq) {
  const std::vector<double>& T = trajectory.time_s;
  if (T.size() == 1 || t_s <= T.front()) {
    *q = trajectory.position.front();
    *dq = T.size() == 1 ? JointVector::Zero() : trajectory.velocity.front();
    return;
  }
  if (t_s >= T.back()) {
    *q = trajectory.position.back();
    *dq = trajectory.velocity.back();
    return;
  }
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(T.begin(), T.end(), t_s) - T.begin()) - 1;
  const double h = T[k + 1] - T[k];
  const double s = (t_s - T[k]) / h;
  const double s2 = s * s, s3 = s2 * s;
  const JointVector& p0 = trajectory.position[k];
  const JointVector& p1 = trajectory.position[k + 1];
  const JointVector m0 = trajectory.velocity[k] * h;
  const JointVector m1 = trajectory.velocity[k + 1] * h;
  *q = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  *dq = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h;
}

}  // namespace declutter::control
