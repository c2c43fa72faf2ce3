#pragma once
/// @file
/// `RosBackend`: the real robot (a WAM with a two-finger gripper and a Kinect) through its ROS 1
/// drivers, behind the same `Backend` interface as the simulator (docs/architecture.md). Built only when
/// DECLUTTER_WITH_ROS is on (the declutter_ros library); this header includes no ROS header.
///
/// What it expects of the robot (README "Running on the real robot"):
/// - arm: a ros_control joint_trajectory_controller (or anything with its semantics) listening on
///   `arm_command_topic` for trajectory_msgs/JointTrajectory; a new command replaces the running one;
/// - joint states (sensor_msgs/JointState) for the 7 arm joints and the gripper joints on
///   `joint_states_topic`, continuously (the WAM's driver publishes at 500 Hz);
/// - gripper: a JointTrajectory controller on `gripper_command_topic`;
/// - depth: the Kinect driver's registered cloud (`points_topic`) or depth image + camera info, and
///   its CameraInfo on `camera_info_topic` (its frame_id names the camera's frame);
/// - the camera's pose in tf (`base_frame` <- the camera frame; e.g. robot_state_publisher with
///   `declutter robot-description`), unless camera_pose_source is "config".
///
/// Safety, before and while anything moves:
/// - `execute` refuses (nothing is sent) trajectories outside the joint limits, faster than the
///   velocity limits, badly timed, or not starting at the measured joints (`CheckTrajectory`);
/// - while a trajectory runs it stops the arm (a one-point hold at the last measured position) when
///   joint states stop arriving (`joint_state_timeout_s`), the tracking error exceeds
///   `path_tolerance_rad`, the goal is not reached `goal_time_tolerance_s` after the end, or the
///   master goes away (then it also throws, and the backend refuses every later call);
/// - with the master gone, nothing new is sent: execute, gripper and sense check it first and throw
///   (and the backend refuses every later call);
/// - a failed trajectory is reported, never resent: the backend never retries anything.
/// All waits are bounded by the configured time-outs (wall-clock).

#include <memory>
#include <string>

#include "control/backend.h"
#include "control/ros/ros_config.h"

namespace declutter::control {

/// Backend over ROS 1 topics. Not copyable. Calls must come from one thread at a time.
class RosBackend final : public Backend {
 public:
  /// Validates `config`, starts this process's ROS node (EnsureRosNode), subscribes to the joint
  /// states and waits (at most connect_timeout_s) for the first arm joint state (and, on simulated
  /// time, for /clock); then, before anything moves, checks the camera: the frame_id of the first
  /// CameraInfo must be known to tf relative to base_frame (camera_pose_source "tf", waiting at
  /// most tf_timeout_s) or equal camera_frame ("config"). Throws BadInput for a bad config, Error if
  /// the master, the joint states or the CameraInfo do not come or the camera frame is refused.
  explicit RosBackend(RosBackendConfig config);
  ~RosBackend() override;
  RosBackend(const RosBackend&) = delete;
  RosBackend& operator=(const RosBackend&) = delete;

  /// Brings the arm home (home(); nothing moves if it is there), then returns the first frame
  /// stamped after the end of the last motion (or after construction) from the configured depth
  /// source, with X_BC from tf at the frame's stamp (or the configuration's pose with
  /// camera_pose_source "config"), and republishes it for a recorder (control/ros/bag.h). Throws
  /// BackendFailure if the arm cannot be brought home, no such frame comes within sense_timeout_s or
  /// tf no longer knows the camera; SensorFailure if the frame is malformed (fields, sizes, encoding)
  /// or in another frame_id than the camera frame checked at start (the executor records a
  /// perception failure).
  perception::DepthFrame sense() override;
  /// The latest measured arm joints; throws BackendFailure if none arrived within joint_state_timeout_s
  /// (waiting at most connect_timeout_s for a fresh one).
  JointVector joints() override;
  /// Checks, sends and monitors `trajectory` (see the file comment). Refusals carry a message
  /// starting with "refused:" and send nothing; other failures have sent a hold. Throws BackendFailure when
  /// the master went away (after sending the hold) or the backend is already broken.
  ExecutionReport execute(const JointTrajectory& trajectory) override;
  /// Sends the configured open/close command and waits until the finger gap has settled (at most
  /// gripper_timeout_s). `holding`: closed on something (gap wider than the closed gap + margin).
  GripperReport gripper(GripperCommand command) override;
  /// A minimum-jerk move (control::MinimumJerkMove) to home_q_rad within home_speed_rad_per_s and
  /// home_acceleration_rad_per_s2 (nothing sent if already there).
  ExecutionReport home() override;

  /// The configuration in use.
  const RosBackendConfig& config() const;
  /// Latest measured finger gap [m]; throws BackendFailure if no gripper joint state has arrived.
  double gripper_opening_m();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Loads the configuration file `config_path` (LoadConfigFile) and connects a RosBackend
/// (what `declutter run --backend ros --config FILE` does). Throws like LoadConfigFile and
/// RosBackend.
std::unique_ptr<Backend> MakeRosBackend(const std::string& config_path);

}  // namespace declutter::control
