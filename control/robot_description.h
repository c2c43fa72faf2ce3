#pragma once
/// @file
/// The robot description for ROS (`robot_description`, robot_state_publisher, RViz, MoveIt): the WAM
/// of models/wam.urdf with the IRI gripper and the Kinect's optical frame added, generated from the
/// same sources as the simulated world (models/gripper.json for the gripper, models/world.json for
/// the camera mount), so that there is one source of the gripper's dimensions.
///
/// What it adds to models/wam.urdf (frames as docs/architecture.md, "Frames and units"):
/// - `gripper_palm` on `tool_plate` (fixed, identity: the MJCF mounts the palm at the tool_plate site);
/// - `gripper_finger_left` / `gripper_finger_right`: prismatic joints (names: `gripper_joint_names`)
///   along +x / -x of the palm, 0 = closed at closed_width_m, upper limit (opening - closed) / 2,
///   positions in metres of slide (the MJCF's slides gripper_left / gripper_right);
/// - `gripper_tcp`: the TCP, frame G (fixed, tcp_from_mount_m along the palm's z);
/// - `camera_frame` (default camera_rgb_optical_frame, x right, y down, z forward) fixed on `base_link`
///   at the world's camera mount (the MJCF's camera "kinect"), or at a calibrated `camera_pose`.
/// The arm's joints are renamed to `arm_joint_names` (the names the robot's /joint_states use).

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "common/gripper_dimensions.h"
#include "common/world_spec.h"

namespace declutter::control {

/// Names and frames of the generated description.
struct RobotDescriptionOptions {
  /// The 7 arm joints as /joint_states names them, J1 first (models/wam.urdf calls them wam_j1..wam_j7).
  std::vector<std::string> arm_joint_names{"wam_j1_joint", "wam_j2_joint", "wam_j3_joint", "wam_j4_joint",
                                           "wam_j5_joint", "wam_j6_joint", "wam_j7_joint"};
  /// The two finger joints (left = +x of the palm, right = -x).
  std::vector<std::string> gripper_joint_names{"gripper_left_joint", "gripper_right_joint"};
  /// The camera's optical frame (the clouds' header.frame_id).
  std::string camera_frame = "camera_rgb_optical_frame";
  /// The URDF to extend; empty = models/wam.urdf under DataRoot().
  std::string wam_urdf_path;
  /// The camera's calibrated pose X_BC (optical frame in base_link); unset = the world's camera mount.
  std::optional<Eigen::Isometry3d> camera_pose;
};

/// The camera's optical frame C in B (x right, y down, z forward) for a camera mount of models/world.json:
/// the pose the MJCF's camera "kinect" has (sim::OffscreenRenderer::CameraPose). Throws Error when
/// image_up_m is parallel to the optical axis.
Eigen::Isometry3d CameraPoseFromMount(const CameraMountSpec& mount);

/// The URDF text (see the file comment). Throws BadInput when the URDF cannot be read, lacks the
/// joints wam_j1..wam_j7 or the link tool_plate, or the option names are not 7 + 2 distinct non-empty names.
std::string RobotDescriptionUrdf(const GripperDimensions& gripper, const WorldSpec& world,
                                 const RobotDescriptionOptions& options = {});

}  // namespace declutter::control
