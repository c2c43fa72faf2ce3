#pragma once
/// @file
/// ROS-free pieces of `RosBackend`: the safety checks a trajectory passes before anything moves, and
/// the reference a running trajectory is tracked against.

#include <string>

#include "control/joint_trajectory.h"
#include "control/ros/ros_config.h"

namespace declutter::control {

/// Checks `trajectory` against the robot's limits before it is sent. Returns "" if it may be sent,
/// otherwise why not, naming the sample and joint (e.g. "sample 4, joint 2: 2.31 rad/s above the
/// velocity limit 2 rad/s"). Refused: an empty trajectory; sizes that disagree (a position and a
/// velocity per sample, as control/joint_trajectory.h defines); times that do not
/// start at 0 or do not strictly increase; a non-finite number; a position outside
/// [lower + margin, upper - margin]; a sample velocity, or the mean speed between two samples,
/// above the velocity limit; a first sample farther than start_tolerance_rad from `q_now`.
std::string CheckTrajectory(const JointTrajectory& trajectory, const RosBackendConfig& config, const JointVector& q_now);

/// Reference of `trajectory` at time `t_s` [s]: control::TrajectoryReference (cubic Hermite, the
/// interpolation every backend tracks), with either output optional (null). Requires a position and a
/// velocity per sample.
void SampleTrajectory(const JointTrajectory& trajectory, double t_s, JointVector* q, JointVector* qd);

/// A two-sample rest-to-rest move from `q0` to `q1` whose peak joint speed (1.5 times the mean speed
/// of a cubic with zero end velocities) is `peak_speed_rad_per_s`; at least `min_duration_s` long.
JointTrajectory RestToRestMove(const JointVector& q0, const JointVector& q1, double peak_speed_rad_per_s,
                               double min_duration_s = 0.5);

}  // namespace declutter::control
