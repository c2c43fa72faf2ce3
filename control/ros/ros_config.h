#pragma once
/// @file
/// Configuration of `RosBackend` (control/ros/ros_backend.h): topics, joint names, limits,
/// tolerances, time-outs, the home and bin poses and the camera calibration, in one JSON file.
/// The defaults describe the project's WAM (models/wam.urdf limits, models/world.json home pose and
/// camera mount, models/gripper.json gripper) driven by ros_control-style controllers and an
/// openni-style Kinect driver; `declutter sim-bridge` speaks exactly these defaults.
///
/// Example file (every field optional; unknown fields are rejected):
///
///     { "arm_command_topic": "/wam/arm_controller/command",
///       "joint_names": ["j1", "j2", "j3", "j4", "j5", "j6", "j7"],
///       "camera_position_m": [0.90, -0.06, 0.73], "camera_quaternion_wxyz": [0, 0.71, -0.71, 0] }

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "control/joint_trajectory.h"
#include "perception/depth_frame.h"

namespace declutter::control {

/// Where `RosBackend::sense` takes its depth from.
enum class RosDepthSource {
  kPoints,  ///< sensor_msgs/PointCloud2 (the driver's registered points, camera optical frame)
  kImage,   ///< sensor_msgs/Image depth (32FC1 metres or 16UC1 millimetres) + sensor_msgs/CameraInfo
};

/// Where `RosBackend::sense` takes the camera pose from.
enum class RosCameraPoseSource {
  kTf,      ///< tf2: the transform from the cloud's frame_id to base_frame
  kConfig,  ///< the typed-in camera_position_m / camera_quaternion_wxyz (clouds must be in camera_frame)
};

/// Everything `RosBackend` needs to know about the robot's ROS interface. Times are seconds: a
/// motion's timing, goal and gripper waits in ROS time (wall-clock on the robot; the simulated time
/// of /clock when the master's /use_sim_time is set, e.g. `declutter sim-bridge --sim-time`), the
/// watchdogs (joint_state_timeout_s, connect/sense/tf time-outs) always wall-clock.
struct RosBackendConfig {
  // --- connection ---
  std::string master_uri;                  ///< ROS master URI; empty = $ROS_MASTER_URI
  std::string node_name = "declutter";     ///< this process's ROS node name
  double connect_timeout_s = 5.0;          ///< bound on waiting for the master, first joint state, subscribers
  double master_check_period_s = 0.25;     ///< how often a running motion checks that the master is alive

  // --- arm ---
  /// Names of the 7 arm joints in the controller and in /joint_states, J1 first.
  std::vector<std::string> joint_names{"wam_j1_joint", "wam_j2_joint", "wam_j3_joint", "wam_j4_joint",
                                       "wam_j5_joint", "wam_j6_joint", "wam_j7_joint"};
  std::string arm_command_topic = "/arm_controller/command";  ///< trajectory_msgs/JointTrajectory (ros_control JTC)
  std::string joint_states_topic = "/joint_states";           ///< sensor_msgs/JointState (arm and gripper joints)
  /// Lower joint limits [rad] (models/wam.urdf = WAM manual Table 6).
  std::vector<double> joint_lower_rad{-2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0};
  /// Upper joint limits [rad].
  std::vector<double> joint_upper_rad{2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0};
  /// Joint speed limits [rad/s] (models/wam.urdf).
  std::vector<double> velocity_limit_rad_per_s{2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0};
  double joint_limit_margin_rad = 0.0;     ///< trajectories must stay this far inside the limits
  double start_tolerance_rad = 0.05;       ///< first sample vs measured joints, per joint
  double goal_tolerance_rad = 0.02;        ///< "reached": every joint this close to the last sample
  double path_tolerance_rad = 0.25;        ///< tracking error bound while moving (then: hold, fail)
  double goal_time_tolerance_s = 2.0;      ///< time allowed after the trajectory's end to reach the goal
  double joint_state_timeout_s = 0.5;      ///< joint states older than this = driver gone (then: hold, fail)
  double hold_time_s = 0.05;               ///< time_from_start of the one-point hold command
  double home_speed_rad_per_s = 0.5;       ///< peak joint speed of home() moves (the thesis used 0.5)
  double home_acceleration_rad_per_s2 = 1.0;  ///< peak joint acceleration of home()'s minimum-jerk move
  /// Home pose [rad]: the arm out of the camera's view (models/world.json home_q_rad).
  std::vector<double> home_q_rad{0.0, -1.9, 0.0, 2.9, 0.0, 0.0, 0.0};
  /// Joint pose above the bin where grasped objects are released [rad] (for the executor). Default:
  /// TCP at (0.05, -0.62, 0.20) in B, pointing down: models/world.json bin centre at drop height.
  std::vector<double> bin_q_rad{-1.49, 0.95, 0.0, 1.85, 0.0, 0.30, 0.0};

  // --- gripper ---
  /// Gripper joints in /joint_states and in the gripper command.
  std::vector<std::string> gripper_joint_names{"gripper_left_joint", "gripper_right_joint"};
  std::string gripper_command_topic = "/gripper_controller/command";  ///< trajectory_msgs/JointTrajectory
  std::vector<double> gripper_open_positions{0.02, 0.02};   ///< command for "open", per gripper joint
  std::vector<double> gripper_close_positions{0.0, 0.0};    ///< command for "close", per gripper joint
  double gripper_motion_time_s = 0.5;      ///< time_from_start of the gripper command's point
  /// Finger gap [m] = gripper_opening_offset_m + gripper_opening_per_unit_m * sum(gripper joint positions)
  /// (the sim's slides: 0 = closed at models/gripper.json closed_width_m, each finger moves outward).
  double gripper_opening_offset_m = 0.03;
  double gripper_opening_per_unit_m = 1.0; ///< see gripper_opening_offset_m
  double gripper_holding_margin_m = 0.003; ///< closed with a gap wider than the closed gap + this = holding
  double gripper_settle_s = 0.2;           ///< the gap must stay within the tolerance this long = settled
  double gripper_settle_tolerance_m = 5e-4;///< see gripper_settle_s
  double gripper_timeout_s = 3.0;          ///< bound on one gripper command

  // --- depth camera ---
  RosDepthSource depth_source = RosDepthSource::kPoints;  ///< JSON: "points" or "image"
  std::string points_topic = "/camera/depth_registered/points";            ///< sensor_msgs/PointCloud2
  std::string depth_image_topic = "/camera/depth_registered/image_raw";    ///< sensor_msgs/Image
  std::string camera_info_topic = "/camera/depth_registered/camera_info";  ///< sensor_msgs/CameraInfo
  /// Intrinsics of the point cloud's camera (points mode; image mode reads CameraInfo). Default:
  /// the Kinect depth defaults, which the simulator renders with.
  perception::CameraIntrinsics intrinsics;
  /// Where the camera pose X_BC comes from: tf (the default: tf2 looks up the cloud's frame_id in
  /// base_frame; JSON "tf") or the typed-in camera_position_m / camera_quaternion_wxyz (JSON "config").
  RosCameraPoseSource camera_pose_source = RosCameraPoseSource::kTf;
  std::string base_frame = "base_link";    ///< the tf frame of B (the robot description's root link)
  /// The camera optical frame the clouds must be in: checked against the CameraInfo's frame_id at
  /// start (before anything moves) and against every cloud's frame_id; with camera_pose_source "tf"
  /// it is only the expected name (tf resolves whatever frame the driver names, once, at start).
  std::string camera_frame = "camera_rgb_optical_frame";
  double tf_timeout_s = 2.0;               ///< bound on waiting for the camera's transform in tf
  /// Topic of the per-step visualization_msgs/MarkerArray (segments, grasps, pushes, the chosen
  /// action; `declutter run --backend ros`); empty = none.
  std::string markers_topic = "/declutter/markers";
  /// Calibrated camera optical frame C (x right, y down, z forward: the frame_id of the driver's
  /// points) in the robot base frame B: position [m]. Default: models/world.json camera mount. Used
  /// only with camera_pose_source "config".
  Eigen::Vector3d camera_position_m{0.65, 0.0, 1.10};
  /// Orientation of C in B as a unit quaternion (w, x, y, z). Default: looking straight down with
  /// +x of B up in the image (models/world.json).
  Eigen::Vector4d camera_quaternion_wxyz{0.0, 0.70710678118654752, -0.70710678118654752, 0.0};
  double sense_timeout_s = 5.0;            ///< bound on waiting for a frame stamped after the last motion

  /// The camera pose X_BC from camera_position_m and camera_quaternion_wxyz.
  Eigen::Isometry3d X_BC() const;
  /// Home pose as a JointVector.
  JointVector home_q() const;
  /// Bin pose as a JointVector.
  JointVector bin_q() const;

  /// Throws BadInput naming the first bad field (prefixed with `source`): wrong counts, non-positive
  /// times or tolerances, lower >= upper, home/bin outside the limits, a non-unit quaternion, ...
  void Validate(const std::string& source = "RosBackendConfig") const;
};

/// Reads a RosBackendConfig from JSON (fields absent keep their defaults; unknown fields rejected),
/// then validates it. `source` names the document in errors. Throws BadInput naming the field.
RosBackendConfig RosBackendConfigFromJson(const nlohmann::json& json, const std::string& source);
/// Loads and validates a configuration file; throws BadInput naming the file and field.
RosBackendConfig LoadRosBackendConfig(const std::string& path);
/// The configuration as JSON (every field; RosBackendConfigFromJson reads it back unchanged).
nlohmann::json RosBackendConfigToJson(const RosBackendConfig& config);

}  // namespace declutter::control
