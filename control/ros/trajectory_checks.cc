#include "control/ros/trajectory_checks.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"

namespace declutter::control {

std::string CheckTrajectory(const JointTrajectory& t, const RosBackendConfig& c, const JointVector& q_now) {
  std::ostringstream os;
  const std::size_t n = t.size();
  if (n == 0) return "empty trajectory";
  if (t.position.size() != n) {
    os << "trajectory has " << n << " times but " << t.position.size() << " positions";
    return os.str();
  }
  if (t.velocity.size() != n) {
    os << "trajectory has " << n << " times but " << t.velocity.size() << " velocities";
    return os.str();
  }
  if (t.time_s[0] != 0.0) {
    os << "first sample at t = " << t.time_s[0] << " s, must be 0";
    return os.str();
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(t.time_s[k]) || !t.position[k].allFinite() || !t.velocity[k].allFinite()) {
      os << "sample " << k << ": non-finite time, position or velocity";
      return os.str();
    }
    if (k > 0 && !(t.time_s[k] > t.time_s[k - 1])) {
      os << "sample " << k << ": time " << t.time_s[k] << " s does not increase (previous " << t.time_s[k - 1] << " s)";
      return os.str();
    }
  }
  const double m = c.joint_limit_margin_rad;
  for (std::size_t k = 0; k < n; ++k) {
    for (int j = 0; j < kNumJoints; ++j) {
      const double q = t.position[k](j);
      if (q < c.joint_lower_rad[j] + m || q > c.joint_upper_rad[j] - m) {
        os << "sample " << k << ", joint " << j + 1 << " (" << c.joint_names[j] << "): " << q
           << " rad outside the joint limits [" << c.joint_lower_rad[j] + m << ", " << c.joint_upper_rad[j] - m << "]";
        return os.str();
      }
      const double v_max = c.velocity_limit_rad_per_s[j];
      if (std::abs(t.velocity[k](j)) > v_max) {
        os << "sample " << k << ", joint " << j + 1 << " (" << c.joint_names[j] << "): velocity " << t.velocity[k](j)
           << " rad/s above the velocity limit " << v_max << " rad/s";
        return os.str();
      }
      if (k > 0) {
        const double mean = std::abs(q - t.position[k - 1](j)) / (t.time_s[k] - t.time_s[k - 1]);
        if (mean > v_max * (1.0 + 1e-9)) {
          os << "samples " << k - 1 << ".." << k << ", joint " << j + 1 << " (" << c.joint_names[j]
             << "): mean speed " << mean << " rad/s above the velocity limit " << v_max << " rad/s";
          return os.str();
        }
      }
    }
  }
  const JointVector d = (t.position[0] - q_now).cwiseAbs();
  Eigen::Index j_worst = 0;
  if (d.maxCoeff(&j_worst) > c.start_tolerance_rad) {
    os << "first sample is " << d(j_worst) << " rad from the measured position of joint " << j_worst + 1 << " ("
       << c.joint_names[j_worst] << "), more than start_tolerance_rad " << c.start_tolerance_rad;
    return os.str();
  }
  return "";
}

void SampleTrajectory(const JointTrajectory& t, double t_s, JointVector* q, JointVector* qd) {
  DECLUTTER_DEMAND(!t.empty() && t.position.size() == t.size() && t.velocity.size() == t.size(), t.size());
  JointVector q_out, qd_out;
  TrajectoryReference(t, t_s, &q_out, &qd_out);  // the interpolation every backend tracks
  if (q) *q = q_out;
  if (qd) *qd = qd_out;
}

}  // namespace declutter::control
