#include "control/ros/ros_config.h"

#include <cmath>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/json_reader.h"

namespace declutter::control {
namespace {

JointVector ToJointVector(const std::vector<double>& v) {
  DECLUTTER_DEMAND(v.size() == kNumJoints, v.size());
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) q(i) = v[i];
  return q;
}

void ReadStrings(const JsonReader& r, const std::string& key, std::vector<std::string>* out) {
  if (!r.Has(key)) return;
  if (!r.json().at(key).is_array()) r.Fail(key, "must be an array of strings");
  std::vector<std::string> values;
  for (const JsonReader& e : r.Elements(key)) {
    if (!e.json().is_string()) e.Fail("must be a string");
    values.push_back(e.json().get<std::string>());
  }
  *out = values;
}

[[noreturn]] void Bad(const std::string& source, const std::string& field, const std::string& message) {
  throw BadInput(source + ": $." + field + ": " + message);
}

template <typename T>
std::string Str(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void RequirePositive(const std::string& source, const std::string& field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) Bad(source, field, "must be > 0 (got " + Str(v) + ")");
}

void RequireNonNegative(const std::string& source, const std::string& field, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) Bad(source, field, "must be >= 0 (got " + Str(v) + ")");
}

void RequireCount(const std::string& source, const std::string& field, std::size_t n, std::size_t want) {
  if (n != want) Bad(source, field, "must have " + Str(want) + " entries (got " + Str(n) + ")");
}

void RequireTopic(const std::string& source, const std::string& field, const std::string& topic) {
  if (topic.empty()) Bad(source, field, "must not be empty");
  for (char c : topic) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '~';
    if (!ok) Bad(source, field, "\"" + topic + "\" is not a valid ROS name (character '" + std::string(1, c) + "')");
  }
}

void RequireNames(const std::string& source, const std::string& field, const std::vector<std::string>& names) {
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

void RosBackendConfig::Validate(const std::string& source) const {
  if (!master_uri.empty() && master_uri.rfind("http://", 0) != 0)
    Bad(source, "master_uri", "must start with http:// (got \"" + master_uri + "\")");
  if (node_name.empty()) Bad(source, "node_name", "must not be empty");
  RequirePositive(source, "connect_timeout_s", connect_timeout_s);
  RequirePositive(source, "master_check_period_s", master_check_period_s);

  RequireCount(source, "joint_names", joint_names.size(), kNumJoints);
  RequireNames(source, "joint_names", joint_names);
  RequireTopic(source, "arm_command_topic", arm_command_topic);
  RequireTopic(source, "joint_states_topic", joint_states_topic);
  RequireCount(source, "joint_lower_rad", joint_lower_rad.size(), kNumJoints);
  RequireCount(source, "joint_upper_rad", joint_upper_rad.size(), kNumJoints);
  RequireCount(source, "velocity_limit_rad_per_s", velocity_limit_rad_per_s.size(), kNumJoints);
  RequireNonNegative(source, "joint_limit_margin_rad", joint_limit_margin_rad);
  for (int i = 0; i < kNumJoints; ++i) {
    const std::string idx = "[" + Str(i) + "]";
    if (!std::isfinite(joint_lower_rad[i])) Bad(source, "joint_lower_rad" + idx, "must be finite");
    if (!(joint_upper_rad[i] - joint_lower_rad[i] > 2.0 * joint_limit_margin_rad))
      Bad(source, "joint_upper_rad" + idx,
          "must exceed joint_lower_rad" + idx + " + 2 joint_limit_margin_rad (got " + Str(joint_upper_rad[i]) +
              " vs " + Str(joint_lower_rad[i]) + ")");
    RequirePositive(source, "velocity_limit_rad_per_s" + idx, velocity_limit_rad_per_s[i]);
  }
  RequirePositive(source, "start_tolerance_rad", start_tolerance_rad);
  RequirePositive(source, "goal_tolerance_rad", goal_tolerance_rad);
  RequirePositive(source, "path_tolerance_rad", path_tolerance_rad);
  if (path_tolerance_rad < goal_tolerance_rad)
    Bad(source, "path_tolerance_rad", "must be >= goal_tolerance_rad (got " + Str(path_tolerance_rad) + ")");
  RequireNonNegative(source, "goal_time_tolerance_s", goal_time_tolerance_s);
  RequirePositive(source, "joint_state_timeout_s", joint_state_timeout_s);
  RequirePositive(source, "hold_time_s", hold_time_s);
  RequirePositive(source, "home_speed_rad_per_s", home_speed_rad_per_s);
  RequirePositive(source, "home_acceleration_rad_per_s2", home_acceleration_rad_per_s2);
  for (const auto& [field, pose] : {std::make_pair("home_q_rad", &home_q_rad), std::make_pair("bin_q_rad", &bin_q_rad)}) {
    RequireCount(source, field, pose->size(), kNumJoints);
    for (int i = 0; i < kNumJoints; ++i) {
      const double q = (*pose)[i];
      if (!(q >= joint_lower_rad[i] + joint_limit_margin_rad && q <= joint_upper_rad[i] - joint_limit_margin_rad))
        Bad(source, std::string(field) + "[" + Str(i) + "]",
            "outside the joint limits [" + Str(joint_lower_rad[i]) + ", " + Str(joint_upper_rad[i]) + "] (got " +
                Str(q) + ")");
    }
  }

  if (gripper_joint_names.empty()) Bad(source, "gripper_joint_names", "must name at least one joint");
  RequireNames(source, "gripper_joint_names", gripper_joint_names);
  for (const std::string& g : gripper_joint_names)
    for (const std::string& j : joint_names)
      if (g == j) Bad(source, "gripper_joint_names", "\"" + g + "\" is also an arm joint");
  RequireTopic(source, "gripper_command_topic", gripper_command_topic);
  RequireCount(source, "gripper_open_positions", gripper_open_positions.size(), gripper_joint_names.size());
  RequireCount(source, "gripper_close_positions", gripper_close_positions.size(), gripper_joint_names.size());
  RequirePositive(source, "gripper_motion_time_s", gripper_motion_time_s);
  if (!std::isfinite(gripper_opening_offset_m)) Bad(source, "gripper_opening_offset_m", "must be finite");
  if (!std::isfinite(gripper_opening_per_unit_m) || gripper_opening_per_unit_m == 0.0)
    Bad(source, "gripper_opening_per_unit_m", "must be finite and non-zero");
  RequireNonNegative(source, "gripper_holding_margin_m", gripper_holding_margin_m);
  RequirePositive(source, "gripper_settle_s", gripper_settle_s);
  RequirePositive(source, "gripper_settle_tolerance_m", gripper_settle_tolerance_m);
  RequirePositive(source, "gripper_timeout_s", gripper_timeout_s);
  if (gripper_timeout_s <= gripper_settle_s)
    Bad(source, "gripper_timeout_s", "must exceed gripper_settle_s (got " + Str(gripper_timeout_s) + ")");

  RequireTopic(source, "points_topic", points_topic);
  RequireTopic(source, "depth_image_topic", depth_image_topic);
  RequireTopic(source, "camera_info_topic", camera_info_topic);
  if (intrinsics.width <= 0) Bad(source, "intrinsics.width", "must be > 0 (got " + Str(intrinsics.width) + ")");
  if (intrinsics.height <= 0) Bad(source, "intrinsics.height", "must be > 0 (got " + Str(intrinsics.height) + ")");
  RequirePositive(source, "intrinsics.fx", intrinsics.fx);
  RequirePositive(source, "intrinsics.fy", intrinsics.fy);
  RequireTopic(source, "base_frame", base_frame);
  RequireTopic(source, "camera_frame", camera_frame);
  if (base_frame == camera_frame) Bad(source, "camera_frame", "must differ from base_frame");
  RequirePositive(source, "tf_timeout_s", tf_timeout_s);
  if (!markers_topic.empty()) RequireTopic(source, "markers_topic", markers_topic);
  if (!camera_position_m.allFinite()) Bad(source, "camera_position_m", "must be finite");
  const double qn = camera_quaternion_wxyz.norm();
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-3)
    Bad(source, "camera_quaternion_wxyz", "must be a unit quaternion (norm " + Str(qn) + ")");
  RequirePositive(source, "sense_timeout_s", sense_timeout_s);
}

RosBackendConfig RosBackendConfigFromJson(const nlohmann::json& json, const std::string& source) {
  JsonReader r(json, source);
  if (!json.is_object()) r.Fail("must be a JSON object");
  RosBackendConfig c;
  r.Optional("master_uri", &c.master_uri);
  r.Optional("node_name", &c.node_name);
  r.Optional("connect_timeout_s", &c.connect_timeout_s);
  r.Optional("master_check_period_s", &c.master_check_period_s);
  ReadStrings(r, "joint_names", &c.joint_names);
  r.Optional("arm_command_topic", &c.arm_command_topic);
  r.Optional("joint_states_topic", &c.joint_states_topic);
  r.Optional("joint_lower_rad", &c.joint_lower_rad);
  r.Optional("joint_upper_rad", &c.joint_upper_rad);
  r.Optional("velocity_limit_rad_per_s", &c.velocity_limit_rad_per_s);
  r.Optional("joint_limit_margin_rad", &c.joint_limit_margin_rad);
  r.Optional("start_tolerance_rad", &c.start_tolerance_rad);
  r.Optional("goal_tolerance_rad", &c.goal_tolerance_rad);
  r.Optional("path_tolerance_rad", &c.path_tolerance_rad);
  r.Optional("goal_time_tolerance_s", &c.goal_time_tolerance_s);
  r.Optional("joint_state_timeout_s", &c.joint_state_timeout_s);
  r.Optional("hold_time_s", &c.hold_time_s);
  r.Optional("home_speed_rad_per_s", &c.home_speed_rad_per_s);
  r.Optional("home_acceleration_rad_per_s2", &c.home_acceleration_rad_per_s2);
  r.Optional("home_q_rad", &c.home_q_rad);
  r.Optional("bin_q_rad", &c.bin_q_rad);
  ReadStrings(r, "gripper_joint_names", &c.gripper_joint_names);
  r.Optional("gripper_command_topic", &c.gripper_command_topic);
  r.Optional("gripper_open_positions", &c.gripper_open_positions);
  r.Optional("gripper_close_positions", &c.gripper_close_positions);
  r.Optional("gripper_motion_time_s", &c.gripper_motion_time_s);
  r.Optional("gripper_opening_offset_m", &c.gripper_opening_offset_m);
  r.Optional("gripper_opening_per_unit_m", &c.gripper_opening_per_unit_m);
  r.Optional("gripper_holding_margin_m", &c.gripper_holding_margin_m);
  r.Optional("gripper_settle_s", &c.gripper_settle_s);
  r.Optional("gripper_settle_tolerance_m", &c.gripper_settle_tolerance_m);
  r.Optional("gripper_timeout_s", &c.gripper_timeout_s);
  if (r.Has("depth_source")) {
    std::string s;
    r.Optional("depth_source", &s);
    if (s == "points") {
      c.depth_source = RosDepthSource::kPoints;
    } else if (s == "image") {
      c.depth_source = RosDepthSource::kImage;
    } else {
      r.Fail("depth_source", "must be \"points\" or \"image\" (got \"" + s + "\")");
    }
  }
  r.Optional("points_topic", &c.points_topic);
  r.Optional("depth_image_topic", &c.depth_image_topic);
  r.Optional("camera_info_topic", &c.camera_info_topic);
  if (r.Has("intrinsics")) {
    const JsonReader k = r.Child("intrinsics");
    k.Optional("width", &c.intrinsics.width);
    k.Optional("height", &c.intrinsics.height);
    k.Optional("fx", &c.intrinsics.fx);
    k.Optional("fy", &c.intrinsics.fy);
    k.Optional("cx", &c.intrinsics.cx);
    k.Optional("cy", &c.intrinsics.cy);
    k.RejectUnknownKeys();
  }
  if (r.Has("camera_pose_source")) {
    std::string s;
    r.Optional("camera_pose_source", &s);
    if (s == "tf") {
      c.camera_pose_source = RosCameraPoseSource::kTf;
    } else if (s == "config") {
      c.camera_pose_source = RosCameraPoseSource::kConfig;
    } else {
      r.Fail("camera_pose_source", "must be \"tf\" or \"config\" (got \"" + s + "\")");
    }
  }
  r.Optional("base_frame", &c.base_frame);
  r.Optional("camera_frame", &c.camera_frame);
  r.Optional("tf_timeout_s", &c.tf_timeout_s);
  r.Optional("markers_topic", &c.markers_topic);
  r.Optional("camera_position_m", &c.camera_position_m);
  r.Optional("camera_quaternion_wxyz", &c.camera_quaternion_wxyz);
  r.Optional("sense_timeout_s", &c.sense_timeout_s);
  r.Has("_comment");
  r.RejectUnknownKeys();
  c.Validate(source);
  return c;
}

RosBackendConfig LoadRosBackendConfig(const std::string& path) {
  return RosBackendConfigFromJson(LoadJsonFile(path), path);
}

nlohmann::json RosBackendConfigToJson(const RosBackendConfig& c) {
  nlohmann::json j;
  j["master_uri"] = c.master_uri;
  j["node_name"] = c.node_name;
  j["connect_timeout_s"] = c.connect_timeout_s;
  j["master_check_period_s"] = c.master_check_period_s;
  j["joint_names"] = c.joint_names;
  j["arm_command_topic"] = c.arm_command_topic;
  j["joint_states_topic"] = c.joint_states_topic;
  j["joint_lower_rad"] = c.joint_lower_rad;
  j["joint_upper_rad"] = c.joint_upper_rad;
  j["velocity_limit_rad_per_s"] = c.velocity_limit_rad_per_s;
  j["joint_limit_margin_rad"] = c.joint_limit_margin_rad;
  j["start_tolerance_rad"] = c.start_tolerance_rad;
  j["goal_tolerance_rad"] = c.goal_tolerance_rad;
  j["path_tolerance_rad"] = c.path_tolerance_rad;
  j["goal_time_tolerance_s"] = c.goal_time_tolerance_s;
  j["joint_state_timeout_s"] = c.joint_state_timeout_s;
  j["hold_time_s"] = c.hold_time_s;
  j["home_speed_rad_per_s"] = c.home_speed_rad_per_s;
  j["home_acceleration_rad_per_s2"] = c.home_acceleration_rad_per_s2;
  j["home_q_rad"] = c.home_q_rad;
  j["bin_q_rad"] = c.bin_q_rad;
  j["gripper_joint_names"] = c.gripper_joint_names;
  j["gripper_command_topic"] = c.gripper_command_topic;
  j["gripper_open_positions"] = c.gripper_open_positions;
  j["gripper_close_positions"] = c.gripper_close_positions;
  j["gripper_motion_time_s"] = c.gripper_motion_time_s;
  j["gripper_opening_offset_m"] = c.gripper_opening_offset_m;
  j["gripper_opening_per_unit_m"] = c.gripper_opening_per_unit_m;
  j["gripper_holding_margin_m"] = c.gripper_holding_margin_m;
  j["gripper_settle_s"] = c.gripper_settle_s;
  j["gripper_settle_tolerance_m"] = c.gripper_settle_tolerance_m;
  j["gripper_timeout_s"] = c.gripper_timeout_s;
  j["depth_source"] = c.depth_source == RosDepthSource::kPoints ? "points" : "image";
  j["points_topic"] = c.points_topic;
  j["depth_image_topic"] = c.depth_image_topic;
  j["camera_info_topic"] = c.camera_info_topic;
  j["intrinsics"] = {{"width", c.intrinsics.width}, {"height", c.intrinsics.height}, {"fx", c.intrinsics.fx},
                     {"fy", c.intrinsics.fy},       {"cx", c.intrinsics.cx},         {"cy", c.intrinsics.cy}};
  j["camera_pose_source"] = c.camera_pose_source == RosCameraPoseSource::kTf ? "tf" : "config";
  j["base_frame"] = c.base_frame;
  j["camera_frame"] = c.camera_frame;
  j["tf_timeout_s"] = c.tf_timeout_s;
  j["markers_topic"] = c.markers_topic;
  j["camera_position_m"] = ToJson(c.camera_position_m);
  j["camera_quaternion_wxyz"] = ToJson(c.camera_quaternion_wxyz);
  j["sense_timeout_s"] = c.sense_timeout_s;
  return j;
}

}  // namespace declutter::control
