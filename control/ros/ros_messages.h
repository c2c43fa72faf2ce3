#pragma once
/// @file
/// Conversions between declutter's types and the ROS 1 messages of the robot's drivers
/// (trajectory_msgs/JointTrajectory, sensor_msgs/JointState, sensor_msgs/PointCloud2,
/// sensor_msgs/Image + CameraInfo). Pure functions; they need no ROS master. Include only from .cc
/// files of control/ros/, tools/cmd_sim_bridge.cc and tests/ros/ (the ROS headers are heavy).

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <string>
#include <vector>

#include "control/joint_trajectory.h"
#include "perception/depth_frame.h"

namespace declutter::control {

/// `trajectory` as a ros_control JointTrajectory command for joints `names` (7 arm joints). The
/// header stamp is 0 ("start now", the joint_trajectory_controller convention).
trajectory_msgs::JointTrajectory ToTrajectoryMsg(const JointTrajectory& trajectory, const std::vector<std::string>& names);
/// A one-point command holding `positions` (velocity 0) reached `time_from_start_s` after receipt:
/// the stop command. Also used for gripper commands.
trajectory_msgs::JointTrajectory HoldMsg(const std::vector<std::string>& names, const std::vector<double>& positions,
                                         double time_from_start_s);
/// The arm trajectory in `msg` with its joints reordered to `names`. Throws BadInput (naming
/// `source`) if a joint of `names` is missing, the points have the wrong sizes, or the times do not
/// increase. Without velocities in every point, all velocities are 0 (the interpolation then stops
/// at every point).
JointTrajectory FromTrajectoryMsg(const trajectory_msgs::JointTrajectory& msg, const std::vector<std::string>& names,
                                  const std::string& source);

/// Positions of joints `names` in `msg`; false if one of them is missing (then `*positions` is
/// unspecified).
bool ExtractPositions(const sensor_msgs::JointState& msg, const std::vector<std::string>& names,
                      std::vector<double>* positions);

/// Converts a depth camera's point cloud (fields x, y, z as FLOAT32, in the camera optical frame C)
/// into a DepthFrame with `intrinsics` and pose `X_BC`. An organized cloud of exactly the
/// intrinsics' size is copied pixel by pixel (depth = z, NaN where z is not finite or <= 0); any
/// other cloud is projected through the intrinsics, keeping the nearest point per pixel. An "rgb"
/// field (packed FLOAT32 or UINT32, openni style) fills DepthFrame::rgb. Stamp -> timestamp_s.
/// Throws BadInput if x, y or z is missing or not FLOAT32, or the data size is inconsistent.
perception::DepthFrame DepthFrameFromCloud(const sensor_msgs::PointCloud2& cloud,
                                           const perception::CameraIntrinsics& intrinsics,
                                           const Eigen::Isometry3d& X_BC);
/// Converts a depth image (32FC1 in metres or 16UC1 in millimetres; 0 or NaN = no measurement) with
/// its CameraInfo (K gives fx, fy, cx, cy) into a DepthFrame with pose `X_BC`. Throws BadInput on
/// another encoding or inconsistent sizes.
perception::DepthFrame DepthFrameFromImage(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                                           const Eigen::Isometry3d& X_BC);
/// The organized cloud a Kinect driver publishes for `frame` (x, y, z in C, plus packed rgb when the
/// frame has colour), NaN where there is no depth, in frame `frame_id`.
sensor_msgs::PointCloud2 CloudFromDepthFrame(const perception::DepthFrame& frame, const std::string& frame_id);

}  // namespace declutter::control

#include <geometry_msgs/TransformStamped.h>

namespace declutter::control {

/// The CameraInfo a Kinect driver publishes beside its cloud: `intrinsics` as K and P, no distortion
/// (plumb_bob, D = 0), R = identity, in frame `frame_id` stamped `stamp`.
sensor_msgs::CameraInfo CameraInfoMsg(const perception::CameraIntrinsics& intrinsics, const std::string& frame_id,
                                      const ros::Time& stamp);
/// `X_PC` (frame `child` in frame `parent`) as a tf transform stamped `stamp`.
geometry_msgs::TransformStamped TransformMsg(const Eigen::Isometry3d& X_PC, const std::string& parent,
                                             const std::string& child, const ros::Time& stamp);
/// The pose a tf transform describes (child in parent).
Eigen::Isometry3d IsometryFromTransform(const geometry_msgs::Transform& transform);

}  // namespace declutter::control
