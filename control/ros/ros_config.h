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

#include "common/config_fields.h"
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
/// The sources' names in the configuration file.
inline const EnumNames<RosDepthSource>& ConfigEnumNames(RosDepthSource) {
  static const EnumNames<RosDepthSource> k = {{RosDepthSource::kPoints, "points"}, {RosDepthSource::kImage, "image"}};
  return k;
}
inline const EnumNames<RosCameraPoseSource>& ConfigEnumNames(RosCameraPoseSource) {
  static const EnumNames<RosCameraPoseSource> k = {{RosCameraPoseSource::kTf, "tf"}, {RosCameraPoseSource::kConfig, "config"}};
  return k;
}

/// The fields of RosBackendConfig (common/config_fields.h).
#define DECLUTTER_ROS_BACKEND_CONFIG_FIELDS(FIELD)                                                                     \
  /* --- connection --- */                                                                                             \
  FIELD(std::string, master_uri, "", Any(), "ROS master URI (http://...); empty = $ROS_MASTER_URI")                    \
  FIELD(std::string, node_name, "declutter", Any(), "this process's ROS node name")                                    \
  FIELD(double, connect_timeout_s, 5.0, Positive(), "bound on waiting for the master, first joint state, subscribers") \
  FIELD(double, master_check_period_s, 0.25, Positive(), "how often a running motion checks that the master is alive") \
  /* --- arm --- */                                                                                                    \
  FIELD(std::vector<std::string>, joint_names, (std::vector<std::string>{"wam_j1_joint", "wam_j2_joint", "wam_j3_joint", "wam_j4_joint", "wam_j5_joint", "wam_j6_joint", "wam_j7_joint"}), Any(), \
        "names of the 7 arm joints in the controller and in /joint_states, J1 first")                                  \
  FIELD(std::string, arm_command_topic, "/arm_controller/command", Any(),                                              \
        "trajectory_msgs/JointTrajectory (ros_control JTC)")                                                           \
  FIELD(std::string, joint_states_topic, "/joint_states", Any(), "sensor_msgs/JointState (arm and gripper joints)")    \
  FIELD(std::vector<double>, joint_lower_rad, (std::vector<double>{-2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0}), Any(), \
        "lower joint limits (models/wam.urdf = WAM manual Table 6)")                                                   \
  FIELD(std::vector<double>, joint_upper_rad, (std::vector<double>{2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0}), Any(),        \
        "upper joint limits")                                                                                          \
  FIELD(std::vector<double>, velocity_limit_rad_per_s, (std::vector<double>{2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0}), Positive(), \
        "joint speed limits (models/wam.urdf)")                                                                        \
  FIELD(double, joint_limit_margin_rad, 0.0, NonNegative(), "trajectories must stay this far inside the limits")       \
  FIELD(double, start_tolerance_rad, 0.05, Positive(), "first sample vs measured joints, per joint")                   \
  FIELD(double, goal_tolerance_rad, 0.02, Positive(), "\"reached\": every joint this close to the last sample")        \
  FIELD(double, path_tolerance_rad, 0.25, Positive(), "tracking error bound while moving (then: hold, fail)")          \
  FIELD(double, goal_time_tolerance_s, 2.0, NonNegative(),                                                             \
        "time allowed after the trajectory's end to reach the goal")                                                   \
  FIELD(double, joint_state_timeout_s, 0.5, Positive(),                                                                \
        "joint states older than this = driver gone (then: hold, fail)")                                               \
  FIELD(double, hold_time_s, 0.05, Positive(), "time_from_start of the one-point hold command")                        \
  FIELD(double, home_speed_rad_per_s, 0.5, Positive(), "peak joint speed of home() moves (the thesis used 0.5)")       \
  FIELD(double, home_acceleration_rad_per_s2, 1.0, Positive(),                                                         \
        "peak joint acceleration of home()'s minimum-jerk move")                                                       \
  FIELD(std::vector<double>, home_q_rad, (std::vector<double>{0.0, -1.9, 0.0, 2.9, 0.0, 0.0, 0.0}), Any(),             \
        "home pose: the arm out of the camera's view (models/world.json home_q_rad)")                                  \
  /* Default: TCP at (0.05, -0.62, 0.20) in B, pointing down: models/world.json bin centre at drop height. */          \
  FIELD(std::vector<double>, bin_q_rad, (std::vector<double>{-1.49, 0.95, 0.0, 1.85, 0.0, 0.30, 0.0}), Any(),          \
        "joint pose above the bin where grasped objects are released")                                                 \
  /* --- gripper --- */                                                                                                \
  FIELD(std::vector<std::string>, gripper_joint_names, (std::vector<std::string>{"gripper_left_joint", "gripper_right_joint"}), Any(), \
        "gripper joints in /joint_states and in the gripper command")                                                  \
  FIELD(std::string, gripper_command_topic, "/gripper_controller/command", Any(), "trajectory_msgs/JointTrajectory")   \
  FIELD(std::vector<double>, gripper_open_positions, (std::vector<double>{0.02, 0.02}), Any(),                         \
        "command for \"open\", per gripper joint")                                                                     \
  FIELD(std::vector<double>, gripper_close_positions, (std::vector<double>{0.0, 0.0}), Any(),                          \
        "command for \"close\", per gripper joint")                                                                    \
  FIELD(double, gripper_motion_time_s, 0.5, Positive(), "time_from_start of the gripper command's point")              \
  /* Finger gap [m] = gripper_opening_offset_m + gripper_opening_per_unit_m * sum(gripper joint positions) (the sim's slides: 0 = closed at models/gripper.json closed_width_m, each finger moves outward). */ \
  FIELD(double, gripper_opening_offset_m, 0.03, Any(), "finger gap at zero gripper joint positions")                   \
  FIELD(double, gripper_opening_per_unit_m, 1.0, Any(),                                                                \
        "finger gap per unit of the summed gripper joint positions (non-zero)")                                        \
  FIELD(double, gripper_holding_margin_m, 0.003, NonNegative(),                                                        \
        "closed with a gap wider than the closed gap + this = holding")                                                \
  FIELD(double, gripper_settle_s, 0.2, Positive(), "the gap must stay within the tolerance this long = settled")       \
  FIELD(double, gripper_settle_tolerance_m, 5e-4, Positive(), "see gripper_settle_s")                                  \
  FIELD(double, gripper_timeout_s, 3.0, Positive(), "bound on one gripper command (> gripper_settle_s)")               \
  /* --- depth camera --- */                                                                                           \
  FIELD(RosDepthSource, depth_source, RosDepthSource::kPoints, Any(), "where the depth comes from")                    \
  FIELD(std::string, points_topic, "/camera/depth_registered/points", Any(), "sensor_msgs/PointCloud2")                \
  FIELD(std::string, depth_image_topic, "/camera/depth_registered/image_raw", Any(), "sensor_msgs/Image")              \
  FIELD(std::string, camera_info_topic, "/camera/depth_registered/camera_info", Any(), "sensor_msgs/CameraInfo")       \
  FIELD(perception::CameraIntrinsics, intrinsics, {}, Any(),                                                           \
        "intrinsics of the point cloud's camera (points mode; image mode reads CameraInfo); default: the Kinect's, which the simulator renders with") \
  /* tf: tf2 looks up the cloud's frame_id in base_frame; config: the typed-in camera_position_m / camera_quaternion_wxyz. */ \
  FIELD(RosCameraPoseSource, camera_pose_source, RosCameraPoseSource::kTf, Any(),                                      \
        "where the camera pose X_BC comes from")                                                                       \
  FIELD(std::string, base_frame, "base_link", Any(), "the tf frame of B (the robot description's root link)")          \
  /* Checked against the CameraInfo's frame_id at start (before anything moves) and against every cloud's frame_id; with camera_pose_source "tf" it is only the expected name (tf resolves whatever frame the driver names, once, at start). */ \
  FIELD(std::string, camera_frame, "camera_rgb_optical_frame", Any(),                                                  \
        "the camera optical frame the clouds must be in")                                                              \
  FIELD(double, tf_timeout_s, 2.0, Positive(), "bound on waiting for the camera's transform in tf")                    \
  FIELD(std::string, markers_topic, "/declutter/markers", Any(),                                                       \
        "per-step visualization_msgs/MarkerArray (run --backend ros); empty = none")                                   \
  /* Calibrated camera optical frame C (x right, y down, z forward: the frame_id of the driver's points) in B. Used only with camera_pose_source "config". */ \
  FIELD(Eigen::Vector3d, camera_position_m, (Eigen::Vector3d{0.65, 0.0, 1.10}), Any(),                                 \
        "position of C in B (default: models/world.json camera mount)")                                                \
  FIELD(Eigen::Vector4d, camera_quaternion_wxyz, (Eigen::Vector4d{0.0, 0.70710678118654752, -0.70710678118654752, 0.0}), Any(), \
        "orientation of C in B, unit quaternion (w, x, y, z); default: straight down, +x of B up in the image")        \
  FIELD(double, sense_timeout_s, 5.0, Positive(), "bound on waiting for a frame stamped after the last motion")

/// Everything `RosBackend` needs to know about the robot's ROS interface. Times are seconds: a
/// motion's timing, goal and gripper waits in ROS time (wall-clock on the robot; the simulated time
/// of /clock when the master's /use_sim_time is set, e.g. `declutter sim-bridge --sim-time`), the
/// watchdogs (joint_state_timeout_s, connect/sense/tf time-outs) always wall-clock.
struct RosBackendConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_ROS_BACKEND_CONFIG_FIELDS)

  /// The camera pose X_BC from camera_position_m and camera_quaternion_wxyz.
  Eigen::Isometry3d X_BC() const;
  /// Home pose as a JointVector.
  JointVector home_q() const;
  /// Bin pose as a JointVector.
  JointVector bin_q() const;

  /// Between fields: wrong counts, lower >= upper, home/bin outside the limits, names empty or
  /// repeated, topics that are no ROS names, a non-unit quaternion, ...
  static void CheckRelations(const RosBackendConfig& c, const ConfigPath& where);
};

}  // namespace declutter::control
