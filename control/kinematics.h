#pragma once
/// @file
/// Forward kinematics, the geometric Jacobian and the joint limits of the WAM with the gripper, read
/// once from models/wam.urdf (chain base_link -> tool_plate, urdfdom) plus the TCP offset
/// `tcp_from_mount_m` of models/gripper.json (the single source of the gripper's dimensions).
///
/// Frames: B = base_link (robot base, MuJoCo world frame); G = the gripper TCP (centre of the
/// fingertip plane, z = approach direction, x = closing axis), `tcp_from_mount_m` along tool_plate z.
/// A `Kinematics` is built once and is read-only afterwards (house rule 1).

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "control/joint_trajectory.h"

namespace declutter::control {

/// The TCP twist Jacobian: rows (v_x, v_y, v_z, w_x, w_y, w_z) in B, at the TCP point.
using Jacobian = Eigen::Matrix<double, 6, kNumJoints>;

/// Where the kinematic model comes from.
#define DECLUTTER_KINEMATICS_CONFIG_FIELDS(FIELD)                                                                      \
  FIELD(std::string, urdf_path, "", Any(), "URDF file; empty = DataPath(\"models/wam.urdf\")")                           \
  FIELD(std::string, gripper_path, "", Any(), "gripper file; empty = DataPath(\"models/gripper.json\")")                 \
  FIELD(double, limit_margin_rad, 0.02, InRangeBelowHigh(0, 0.5),                                                      \
        "safety margin kept inside each URDF position limit (both ends)")
struct KinematicsConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_KINEMATICS_CONFIG_FIELDS)
};

/// Position limits of the arm (already shrunk by the margin), velocity and effort limits (URDF).
struct JointLimits {
  JointVector lower_rad;                 ///< lowest allowed position (URDF lower + margin)
  JointVector upper_rad;                 ///< highest allowed position (URDF upper - margin)
  JointVector velocity_rad_per_s;        ///< URDF velocity limit
  JointVector effort_nm;                 ///< URDF effort limit

  /// True if every joint of q lies within [lower_rad - tol_rad, upper_rad + tol_rad].
  bool Contains(const JointVector& q, double tol_rad = 0.0) const;
  /// q clamped into the limits.
  JointVector Clamp(const JointVector& q) const;
  /// The middle of each joint's range.
  JointVector Middle() const { return 0.5 * (lower_rad + upper_rad); }
};

/// The WAM + gripper chain. Immutable after construction.
class Kinematics {
 public:
  /// Number of frames `LinkFrames` returns: base_link, the 7 moving links, tool_plate, TCP.
  static constexpr int kNumFrames = kNumJoints + 3;

  /// Loads the chain base_link -> tool_plate from `config.urdf_path` and the TCP offset from
  /// `config.gripper_path`. Throws BadInput (naming the file and the problem) if the URDF cannot be
  /// parsed, lacks either link, or the chain does not have exactly 7 revolute joints.
  explicit Kinematics(const KinematicsConfig& config = {});
  /// Builds from URDF text (for tests) and an explicit TCP offset beyond tool_plate along its z [m].
  static Kinematics FromUrdfText(const std::string& urdf_xml, double tcp_from_mount_m, double limit_margin_rad,
                                 const std::string& source = "<urdf>");

  /// TCP pose X_BG at joint positions q [rad].
  Eigen::Isometry3d Tcp(const JointVector& q) const;
  /// Tool-plate pose X_B,tool_plate.
  Eigen::Isometry3d ToolPlate(const JointVector& q) const;
  /// Every frame in B: base_link, shoulder_yaw_link, ..., wrist_palm_link, tool_plate, TCP
  /// (the names are `frame_names()`).
  std::array<Eigen::Isometry3d, kNumFrames> LinkFrames(const JointVector& q) const;
  /// Geometric Jacobian of the TCP: [v; w] = J(q) dq, v the TCP point's velocity, both in B.
  Jacobian TcpJacobian(const JointVector& q) const;
  /// TCP pose and Jacobian in one pass (what IK needs).
  void TcpAndJacobian(const JointVector& q, Eigen::Isometry3d* X_BG, Jacobian* J) const;

  /// Joint limits (position limits with the configured margin).
  const JointLimits& limits() const { return limits_; }
  /// Joint limits as written in the URDF (no margin).
  const JointLimits& urdf_limits() const { return urdf_limits_; }
  /// URDF joint names, J1 first.
  const std::array<std::string, kNumJoints>& joint_names() const { return joint_names_; }
  /// Names of the frames of `LinkFrames` (the last one is "tcp").
  const std::array<std::string, kNumFrames>& frame_names() const { return frame_names_; }
  /// TCP offset beyond the tool plate along its z [m].
  double tcp_from_mount_m() const { return tcp_from_mount_m_; }

 private:
  struct Unbuilt {};
  explicit Kinematics(Unbuilt) {}
  void Build(const std::string& urdf_xml, const std::string& source, double tcp_from_mount_m, double margin_rad);

  std::array<Eigen::Isometry3d, kNumJoints> X_parent_joint_;  ///< joint frame in its parent link frame at q = 0
  std::array<Eigen::Vector3d, kNumJoints> axis_;               ///< joint axis in the joint (child) frame, unit
  Eigen::Isometry3d X_L7_tool_ = Eigen::Isometry3d::Identity();  ///< tool_plate in the last moving link
  Eigen::Isometry3d X_tool_G_ = Eigen::Isometry3d::Identity();   ///< TCP in tool_plate
  JointLimits limits_;
  JointLimits urdf_limits_;
  std::array<std::string, kNumJoints> joint_names_;
  std::array<std::string, kNumFrames> frame_names_;
  double tcp_from_mount_m_ = 0.0;
};

/// The 6-D pose error of X_BG against the target X_BT, in B: (p_T - p_G, angle-axis of R_T R_G^T).
Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& X_BG, const Eigen::Isometry3d& X_BT);

}  // namespace declutter::control
