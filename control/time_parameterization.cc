#include "control/time_parameterization.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace declutter::control {

std::vector<JointVector> JointLine(const JointVector& a, const JointVector& b, double max_step_rad) {
  DECLUTTER_THROW_UNLESS(max_step_rad > 0, "JointLine: max_step_rad must be > 0", max_step_rad);
  const double span = (b - a).cwiseAbs().maxCoeff();
  const int n = std::max(1, static_cast<int>(std::ceil(span / max_step_rad)));
  std::vector<JointVector> out;
  out.reserve(n + 1);
  for (int i = 0; i <= n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return out;
}

JointTrajectory TimeParameterize(const std::vector<JointVector>& waypoints_in, const std::vector<double>& tcp_arc_in,
                                 const TimingLimits& limits) {
  DECLUTTER_THROW_UNLESS(!waypoints_in.empty(), "TimeParameterize: no waypoints");
  DECLUTTER_THROW_UNLESS((limits.velocity_rad_per_s.array() > 0).all(), "TimingLimits.velocity_rad_per_s must be > 0",
                         limits.velocity_rad_per_s.transpose());
  DECLUTTER_THROW_UNLESS((limits.acceleration_rad_per_s2.array() > 0).all(),
                         "TimingLimits.acceleration_rad_per_s2 must be > 0", limits.acceleration_rad_per_s2.transpose());
  DECLUTTER_THROW_UNLESS(limits.cartesian_speed_m_per_s >= 0, "TimingLimits.cartesian_speed_m_per_s must be >= 0",
                         limits.cartesian_speed_m_per_s);
  const bool cartesian = limits.cartesian_speed_m_per_s > 0;
  DECLUTTER_THROW_UNLESS(!cartesian || tcp_arc_in.size() + 1 == waypoints_in.size(),
                         "TimeParameterize: tcp_arc_m needs one entry per piece", tcp_arc_in.size(), waypoints_in.size());

  // Merge duplicates (their TCP arcs add up).
  std::vector<JointVector> q{waypoints_in.front()};
  std::vector<double> arc;
  double pending_arc = 0;
  for (std::size_t i = 1; i < waypoints_in.size(); ++i) {
    pending_arc += cartesian ? tcp_arc_in[i - 1] : 0.0;
    if ((waypoints_in[i] - q.back()).cwiseAbs().maxCoeff() < 1e-12) continue;
    q.push_back(waypoints_in[i]);
    arc.push_back(pending_arc);
    pending_arc = 0;
  }
  JointTrajectory traj;
  if (q.size() == 1) {
    traj.time_s = {0.0};
    traj.position = {q[0]};
    traj.velocity = {JointVector::Zero()};
    return traj;
  }

  if (q.size() == 2) {  // one piece: split it, so that the speed can rise above zero in the middle
    q.insert(q.begin() + 1, 0.5 * (q[0] + q[1]));
    arc = {0.5 * arc[0], 0.5 * arc[0]};
  }

  // Path parameter s: piece i has length ds_i = max_j |dq_ij| and direction d_i = dq_i / ds_i.
  const std::size_t n = q.size() - 1;  // pieces
  std::vector<double> ds(n), v_piece(n), a_piece(n);
  std::vector<JointVector> dir(n);
  for (std::size_t i = 0; i < n; ++i) {
    const JointVector d = q[i + 1] - q[i];
    ds[i] = d.cwiseAbs().maxCoeff();
    dir[i] = d / ds[i];
    double v = std::numeric_limits<double>::infinity(), a = v;
    for (int j = 0; j < kNumJoints; ++j) {
      const double g = std::abs(dir[i][j]);
      if (g < 1e-12) continue;
      v = std::min(v, limits.velocity_rad_per_s[j] / g);
      a = std::min(a, limits.acceleration_rad_per_s2[j] / g);
    }
    if (cartesian && arc[i] > 1e-12) v = std::min(v, limits.cartesian_speed_m_per_s * ds[i] / arc[i]);
    v_piece[i] = v;
    a_piece[i] = a;
  }
  // Largest path speed at each waypoint: rest at both ends, below both neighbouring pieces' limits,
  // reachable forwards and stoppable backwards with each piece's acceleration limit.
  std::vector<double> w(n + 1);
  w[0] = 0;
  w[n] = 0;
  for (std::size_t k = 1; k < n; ++k) w[k] = std::min(v_piece[k - 1], v_piece[k]);
  for (std::size_t k = 0; k < n; ++k) w[k + 1] = std::min(w[k + 1], std::sqrt(w[k] * w[k] + 2 * a_piece[k] * ds[k]));
  for (std::size_t k = n; k-- > 0;) w[k] = std::min(w[k], std::sqrt(w[k + 1] * w[k + 1] + 2 * a_piece[k] * ds[k]));

  traj.time_s.resize(n + 1);
  traj.position = q;
  traj.velocity.resize(n + 1);
  traj.time_s[0] = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double sum = w[k] + w[k + 1];
    DECLUTTER_DEMAND(sum > 0, "TimeParameterize: a piece with zero speed at both ends", k);
    traj.time_s[k + 1] = traj.time_s[k] + 2 * ds[k] / sum;
  }
  for (std::size_t k = 0; k <= n; ++k) {
    JointVector d;
    if (k == 0) d = dir[0];
    else if (k == n) d = dir[n - 1];
    else d = 0.5 * (dir[k - 1] + dir[k]);
    traj.velocity[k] = d * w[k];
  }
  return traj;
}

JointTrajectory MinimumJerkMove(const JointVector& a, const JointVector& b, double max_speed_rad_per_s,
                                double max_acceleration_rad_per_s2, double dt_s) {
  DECLUTTER_THROW_UNLESS(max_speed_rad_per_s > 0 && max_acceleration_rad_per_s2 > 0 && dt_s > 0, max_speed_rad_per_s,
                         max_acceleration_rad_per_s2, dt_s);
  const double d = (b - a).cwiseAbs().maxCoeff();
  // Quintic s(u) = 10u^3 - 15u^4 + 6u^5: peak ds/du 1.875, peak d2s/du2 10/sqrt(3) = 5.7735.
  const double T = std::max({1.875 * d / max_speed_rad_per_s, std::sqrt(5.7735 * d / max_acceleration_rad_per_s2), 2 * dt_s});
  const int n = std::max(2, static_cast<int>(std::ceil(T / dt_s)));
  JointTrajectory t;
  for (int i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / n;
    const double s = u * u * u * (10 - 15 * u + 6 * u * u);
    const double ds = 30 * u * u * (1 - u) * (1 - u) / T;
    t.time_s.push_back(u * T);
    t.position.push_back(a + s * (b - a));
    t.velocity.push_back(ds * (b - a));
  }
  return t;
}

}  // namespace declutter::control
