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

}  // namespace declutter::control
