#pragma once
/// @file
/// Time parameterisation of a piecewise-linear joint path under per-joint velocity and acceleration
/// limits and an optional Cartesian (TCP) speed limit: the path parameter's speed profile is the
/// largest one that respects all limits, found by a forward and a backward pass over the waypoints
/// (the classical phase-plane bang-bang construction, e.g. Kunz & Stilman 2012, restricted to
/// piecewise-constant path acceleration). The trajectory starts and ends at rest. Also the house's one
/// rest-to-rest move between two joint poses (MinimumJerkMove).

#include <vector>

#include "control/joint_trajectory.h"

namespace declutter::control {

/// Limits for `TimeParameterize`.
struct TimingLimits {
  JointVector velocity_rad_per_s = JointVector::Constant(1.0);       ///< per-joint speed limit
  JointVector acceleration_rad_per_s2 = JointVector::Constant(1.0);  ///< per-joint acceleration limit
  double cartesian_speed_m_per_s = 0.0;  ///< TCP speed limit; 0 = none (then tcp_arc_m is ignored)
};

/// Times the path through `waypoints` (at least one). `tcp_arc_m[i]` is the TCP distance travelled
/// between waypoints i and i+1 (size waypoints.size() - 1, or empty when there is no Cartesian limit).
/// Consecutive duplicate waypoints are merged. Samples are the waypoints, with velocities for the
/// backend's cubic Hermite interpolation (exact for the constant path acceleration of each piece).
/// Throws BadInput if the limits are not positive or tcp_arc_m has the wrong size.
JointTrajectory TimeParameterize(const std::vector<JointVector>& waypoints, const std::vector<double>& tcp_arc_m,
                                 const TimingLimits& limits);

/// Samples `TimeParameterize` inputs for a straight joint-space line from a to b, with at most
/// `max_step_rad` between consecutive waypoints (always at least the two ends).
std::vector<JointVector> JointLine(const JointVector& a, const JointVector& b, double max_step_rad);

/// A minimum-jerk (quintic) joint move from a to b at rest at both ends, sampled every `dt_s`, whose
/// duration keeps the peak joint speed and acceleration within the given limits (at least two
/// samples, 2 dt_s long). The one rest-to-rest move of the house: every backend's home() and the
/// tests' simple moves. Throws Error unless the limits and dt_s are positive.
JointTrajectory MinimumJerkMove(const JointVector& a, const JointVector& b, double max_speed_rad_per_s,
                                double max_acceleration_rad_per_s2, double dt_s = 0.05);

}  // namespace declutter::control
