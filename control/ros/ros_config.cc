#include "control/ros/ros_config.h"

#include <cmath>
#include <set>
#include <sstream>

#include "common/error.h"

namespace declutter::control {
namespace {

JointVector ToJointVector(const std::vector<double>& v) {
  DECLUTTER_DEMAND(v.size() == kNumJoints, v.size());
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) q(i) = v[i];
  return q;
}

// `where` is the config's location ("robot.json: $"); `field` may carry an index ("home_q_rad[3]").
[[noreturn]] void Bad(const ConfigPath& where, const std::string& field, const std::string& message) {
  throw BadInput(where.Str() + "." + field + ": " + message);
}

template <typename T>
std::string Str(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void RequireCount(const ConfigPath& source, const std::string& field, std::size_t n, std::size_t want) {
  if (n != want) Bad(source, field, "must have " + Str(want) + " entries (got " + Str(n) + ")");
}

void RequireTopic(const ConfigPath& source, const std::string& field, const std::string& topic) {
  if (topic.empty()) Bad(source, field, "must not be empty");
  for (char c : topic) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '~';
    if (!ok) Bad(source, field, "\"" + topic + "\" is not a valid ROS name (character '" + std::string(1, c) + "')");
  }
}

void RequireNames(const ConfigPath& source, const std::string& field, const std::vector<std::string>& names) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) Bad(source, field + "[" + Str(i) + "]", "must not be empty");
    if (!seen.insert(names[i]).second) Bad(source, field + "[" + Str(i) + "]", "duplicate name \"" + names[i] + "\"");
  }
}

}  // namespace

Eigen::Isometry3d RosBackendConfig::X_BC() const {
  const Eigen::Quaterniond q(camera_quaternion_wxyz(0), camera_quaternion_wxyz(1), camera_quaternion_wxyz(2),
                             camera_quaternion_wxyz(3));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = camera_position_m;
  return X;
}

JointVector RosBackendConfig::home_q() const { return ToJointVector(home_q_rad); }
JointVector RosBackendConfig::bin_q() const { return ToJointVector(bin_q_rad); }

void RosBackendConfig::CheckRelations(const RosBackendConfig& c, const ConfigPath& source) {
  // Each field's own range (Positive(), NonNegative(), per element too) is checked before this, from
  // its declaration.
  if (!c.master_uri.empty() && c.master_uri.rfind("http://", 0) != 0)
    Bad(source, "master_uri", "must start with http:// (got \"" + c.master_uri + "\")");
  if (c.node_name.empty()) Bad(source, "node_name", "must not be empty");

  RequireCount(source, "joint_names", c.joint_names.size(), kNumJoints);
  RequireNames(source, "joint_names", c.joint_names);
  RequireTopic(source, "arm_command_topic", c.arm_command_topic);
  RequireTopic(source, "joint_states_topic", c.joint_states_topic);
  RequireCount(source, "joint_lower_rad", c.joint_lower_rad.size(), kNumJoints);
  RequireCount(source, "joint_upper_rad", c.joint_upper_rad.size(), kNumJoints);
  RequireCount(source, "velocity_limit_rad_per_s", c.velocity_limit_rad_per_s.size(), kNumJoints);
  for (int i = 0; i < kNumJoints; ++i) {
    const std::string idx = "[" + Str(i) + "]";
    if (!std::isfinite(c.joint_lower_rad[i])) Bad(source, "joint_lower_rad" + idx, "must be finite");
    if (!(c.joint_upper_rad[i] - c.joint_lower_rad[i] > 2.0 * c.joint_limit_margin_rad))
      Bad(source, "joint_upper_rad" + idx,
          "must exceed joint_lower_rad" + idx + " + 2 joint_limit_margin_rad (got " + Str(c.joint_upper_rad[i]) +
              " vs " + Str(c.joint_lower_rad[i]) + ")");
  }
  if (c.path_tolerance_rad < c.goal_tolerance_rad)
    Bad(source, "path_tolerance_rad", "must be >= goal_tolerance_rad (got " + Str(c.path_tolerance_rad) + ")");
  for (const auto& [field, pose] : {std::make_pair("home_q_rad", &c.home_q_rad), std::make_pair("bin_q_rad", &c.bin_q_rad)}) {
    RequireCount(source, field, pose->size(), kNumJoints);
    for (int i = 0; i < kNumJoints; ++i) {
      const double q = (*pose)[i];
      if (!(q >= c.joint_lower_rad[i] + c.joint_limit_margin_rad && q <= c.joint_upper_rad[i] - c.joint_limit_margin_rad))
        Bad(source, std::string(field) + "[" + Str(i) + "]",
            "outside the joint limits [" + Str(c.joint_lower_rad[i]) + ", " + Str(c.joint_upper_rad[i]) + "] (got " +
                Str(q) + ")");
    }
  }

  if (c.gripper_joint_names.empty()) Bad(source, "gripper_joint_names", "must name at least one joint");
  RequireNames(source, "gripper_joint_names", c.gripper_joint_names);
  for (const std::string& g : c.gripper_joint_names)
    for (const std::string& j : c.joint_names)
      if (g == j) Bad(source, "gripper_joint_names", "\"" + g + "\" is also an arm joint");
  RequireTopic(source, "gripper_command_topic", c.gripper_command_topic);
  RequireCount(source, "gripper_open_positions", c.gripper_open_positions.size(), c.gripper_joint_names.size());
  RequireCount(source, "gripper_close_positions", c.gripper_close_positions.size(), c.gripper_joint_names.size());
  if (!std::isfinite(c.gripper_opening_offset_m)) Bad(source, "gripper_opening_offset_m", "must be finite");
  if (!std::isfinite(c.gripper_opening_per_unit_m) || c.gripper_opening_per_unit_m == 0.0)
    Bad(source, "gripper_opening_per_unit_m", "must be finite and non-zero");
  if (c.gripper_timeout_s <= c.gripper_settle_s)
    Bad(source, "gripper_timeout_s", "must exceed gripper_settle_s (got " + Str(c.gripper_timeout_s) + ")");

  RequireTopic(source, "points_topic", c.points_topic);
  RequireTopic(source, "depth_image_topic", c.depth_image_topic);
  RequireTopic(source, "camera_info_topic", c.camera_info_topic);
  RequireTopic(source, "base_frame", c.base_frame);
  RequireTopic(source, "camera_frame", c.camera_frame);
  if (c.base_frame == c.camera_frame) Bad(source, "camera_frame", "must differ from base_frame");
  if (!c.markers_topic.empty()) RequireTopic(source, "markers_topic", c.markers_topic);
  if (!c.camera_position_m.allFinite()) Bad(source, "camera_position_m", "must be finite");
  const double qn = c.camera_quaternion_wxyz.norm();
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-3)
    Bad(source, "camera_quaternion_wxyz", "must be a unit quaternion (norm " + Str(qn) + ")");
}

}  // namespace declutter::control
