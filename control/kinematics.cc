#include "control/kinematics.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/json_reader.h"
#include "common/paths.h"

namespace declutter::control {
namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

/// Rotation about the unit axis `a` by `angle`, fast path for the z axis (every WAM joint).
Eigen::Matrix3d AxisRotation(const Eigen::Vector3d& a, double angle) {
  if (a.x() == 0.0 && a.y() == 0.0 && a.z() == 1.0) {
    const double c = std::cos(angle), s = std::sin(angle);
    Eigen::Matrix3d R;
    R << c, -s, 0, s, c, 0, 0, 0, 1;
    return R;
  }
  return Eigen::AngleAxisd(angle, a).toRotationMatrix();
}

}  // namespace

bool JointLimits::Contains(const JointVector& q, double tol_rad) const {
  return ((q - lower_rad).array() >= -tol_rad).all() && ((upper_rad - q).array() >= -tol_rad).all();
}

JointVector JointLimits::Clamp(const JointVector& q) const { return q.cwiseMax(lower_rad).cwiseMin(upper_rad); }

Kinematics::Kinematics(const KinematicsConfig& config) {
  ValidateConfig(config, "KinematicsConfig");
  const std::string urdf_path = config.urdf_path.empty() ? DataPath("models/wam.urdf") : config.urdf_path;
  const std::string gripper_path =
      config.gripper_path.empty() ? DataPath("models/gripper.json") : config.gripper_path;
  const GripperDimensions gripper = LoadGripperDimensions(gripper_path);
  Build(ReadTextFile(urdf_path), urdf_path, gripper.tcp_from_mount_m, config.limit_margin_rad);
}

Kinematics Kinematics::FromUrdfText(const std::string& urdf_xml, double tcp_from_mount_m, double limit_margin_rad,
                                    const std::string& source) {
  Kinematics k{Unbuilt{}};
  k.Build(urdf_xml, source, tcp_from_mount_m, limit_margin_rad);
  return k;
}

void Kinematics::Build(const std::string& urdf_xml, const std::string& source, double tcp_from_mount_m,
                       double margin_rad) {
  DECLUTTER_THROW_UNLESS(tcp_from_mount_m >= 0.0, source, tcp_from_mount_m);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw BadInput(source + ": cannot parse the URDF");
  if (!model->getLink("base_link")) throw BadInput(source + ": no link 'base_link'");
  urdf::LinkConstSharedPtr link = model->getLink("tool_plate");
  if (!link) throw BadInput(source + ": no link 'tool_plate'");

  // Walk from tool_plate up to base_link, then reverse: joints in chain order.
  std::vector<urdf::JointConstSharedPtr> chain;
  std::vector<std::string> child_links;
  for (int guard = 0; link->name != "base_link"; ++guard) {
    if (guard > 100 || !link->parent_joint) {
      throw BadInput(source + ": link '" + link->name + "' has no path to base_link");
    }
    chain.push_back(link->parent_joint);
    child_links.push_back(link->name);
    link = model->getLink(link->parent_joint->parent_link_name);
    if (!link) throw BadInput(source + ": missing parent link of joint '" + chain.back()->name + "'");
  }
  std::reverse(chain.begin(), chain.end());
  std::reverse(child_links.begin(), child_links.end());

  // Fold fixed joints into the next joint's origin (or into the tool transform at the end).
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  int n = 0;
  frame_names_[0] = "base_link";
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const urdf::Joint& j = *chain[i];
    const Eigen::Isometry3d X = pending * ToIsometry(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::FIXED) {
      pending = X;
      continue;
    }
    if (j.type != urdf::Joint::REVOLUTE) {
      throw BadInput(source + ": joint '" + j.name + "' on the chain is neither revolute nor fixed");
    }
    if (n >= kNumJoints) throw BadInput(source + ": more than 7 revolute joints between base_link and tool_plate");
    if (!j.limits) throw BadInput(source + ": joint '" + j.name + "' has no <limit>");
    X_parent_joint_[n] = X;
    axis_[n] = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis_[n].norm() > 0.5)) throw BadInput(source + ": joint '" + j.name + "' has a zero axis");
    axis_[n].normalize();
    joint_names_[n] = j.name;
    frame_names_[n + 1] = child_links[i];
    urdf_limits_.lower_rad[n] = j.limits->lower;
    urdf_limits_.upper_rad[n] = j.limits->upper;
    urdf_limits_.velocity_rad_per_s[n] = j.limits->velocity;
    urdf_limits_.effort_nm[n] = j.limits->effort;
    if (!(j.limits->upper - j.limits->lower > 2 * margin_rad)) {
      throw BadInput(source + ": joint '" + j.name + "' range is not larger than twice the limit margin");
    }
    pending = Eigen::Isometry3d::Identity();
    ++n;
  }
  if (n != kNumJoints) throw BadInput(source + ": expected 7 revolute joints from base_link to tool_plate, found " + std::to_string(n));
  X_L7_tool_ = pending;
  frame_names_[kNumJoints + 1] = "tool_plate";
  frame_names_[kNumJoints + 2] = "tcp";
  X_tool_G_ = Eigen::Isometry3d::Identity();
  X_tool_G_.translation() = Eigen::Vector3d(0, 0, tcp_from_mount_m);
  tcp_from_mount_m_ = tcp_from_mount_m;
  limits_ = urdf_limits_;
  limits_.lower_rad.array() += margin_rad;
  limits_.upper_rad.array() -= margin_rad;
}

std::array<Eigen::Isometry3d, Kinematics::kNumFrames> Kinematics::LinkFrames(const JointVector& q) const {
  std::array<Eigen::Isometry3d, kNumFrames> X;
  X[0] = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kNumJoints; ++i) {
    Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
    R.linear() = AxisRotation(axis_[i], q[i]);
    X[i + 1] = X[i] * X_parent_joint_[i] * R;
  }
  X[kNumJoints + 1] = X[kNumJoints] * X_L7_tool_;
  X[kNumJoints + 2] = X[kNumJoints + 1] * X_tool_G_;
  return X;
}

Eigen::Isometry3d Kinematics::Tcp(const JointVector& q) const { return LinkFrames(q)[kNumJoints + 2]; }

Eigen::Isometry3d Kinematics::ToolPlate(const JointVector& q) const { return LinkFrames(q)[kNumJoints + 1]; }

void Kinematics::TcpAndJacobian(const JointVector& q, Eigen::Isometry3d* X_BG, Jacobian* J) const {
  const auto X = LinkFrames(q);
  *X_BG = X[kNumJoints + 2];
  const Eigen::Vector3d p = X_BG->translation();
  for (int i = 0; i < kNumJoints; ++i) {
    // Joint i rotates link frame i+1 about its own axis; the axis and origin are the same before
    // and after the joint rotation.
    const Eigen::Vector3d z = X[i + 1].linear() * axis_[i];
    const Eigen::Vector3d o = X[i + 1].translation();
    J->block<3, 1>(0, i) = z.cross(p - o);
    J->block<3, 1>(3, i) = z;
  }
}

Jacobian Kinematics::TcpJacobian(const JointVector& q) const {
  Eigen::Isometry3d X;
  Jacobian J;
  TcpAndJacobian(q, &X, &J);
  return J;
}

Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& X_BG, const Eigen::Isometry3d& X_BT) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = X_BT.translation() - X_BG.translation();
  const Eigen::AngleAxisd aa(X_BT.linear() * X_BG.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

}  // namespace declutter::control
