#include "control/robot_description.h"

#include <charconv>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/paths.h"

namespace declutter::control {
namespace {

/// The shortest text that reads back as exactly `v`.
std::string Num(double v) {
  if (v == 0.0) return "0";  // also -0
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string Xyz(double x, double y, double z) { return Num(x) + " " + Num(y) + " " + Num(z); }

/// URDF rpy (fixed axes X, then Y, then Z: R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix.
std::string Rpy(const Eigen::Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  double roll, yaw;
  if (std::abs(std::cos(pitch)) > 1e-9) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {  // gimbal lock: put everything into yaw
    roll = 0.0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return Xyz(roll, pitch, yaw);
}

std::string BoxLink(const std::string& name, const Eigen::Vector3d& center, const Eigen::Vector3d& size, double mass_kg,
                    const char* rgba) {
  std::ostringstream x;
  const std::string origin = "<origin xyz=\"" + Xyz(center.x(), center.y(), center.z()) + "\" rpy=\"0 0 0\"/>";
  const std::string geometry = "<geometry><box size=\"" + Xyz(size.x(), size.y(), size.z()) + "\"/></geometry>";
  x << "  <link name=\"" << name << "\">\n";
  if (mass_kg > 0) {
    const double ixx = mass_kg * (size.y() * size.y() + size.z() * size.z()) / 12.0;
    const double iyy = mass_kg * (size.x() * size.x() + size.z() * size.z()) / 12.0;
    const double izz = mass_kg * (size.x() * size.x() + size.y() * size.y()) / 12.0;
    x << "    <inertial>" << origin << "<mass value=\"" << Num(mass_kg) << "\"/><inertia ixx=\"" << Num(ixx)
      << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << Num(iyy) << "\" iyz=\"0\" izz=\"" << Num(izz) << "\"/></inertial>\n";
  }
  x << "    <visual>" << origin << geometry << "<material name=\"" << name << "_material\"><color rgba=\"" << rgba
    << "\"/></material></visual>\n";
  if (mass_kg > 0) x << "    <collision>" << origin << geometry << "</collision>\n";
  x << "  </link>\n";
  return x.str();
}

std::string FixedJoint(const std::string& name, const std::string& parent, const std::string& child,
                       const Eigen::Isometry3d& X) {
  const Eigen::Vector3d p = X.translation();
  return "  <joint name=\"" + name + "\" type=\"fixed\">\n    <parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/>\n    <origin xyz=\"" + Xyz(p.x(), p.y(), p.z()) + "\" rpy=\"" + Rpy(X.linear()) + "\"/>\n  </joint>\n";
}

}  // namespace

Eigen::Isometry3d CameraPoseFromMount(const CameraMountSpec& mount) {
  // As sim/world.cc builds the MJCF camera (x right, y up, looking along -z), then as
  // OffscreenRenderer::CameraPose turns it into the optical frame (y and z flipped).
  const Eigen::Vector3d z_cam = -(mount.look_at_m - mount.position_m).normalized();
  Eigen::Vector3d y_cam = mount.image_up_m - mount.image_up_m.dot(z_cam) * z_cam;
  DECLUTTER_THROW_UNLESS(y_cam.norm() > 1e-6, "camera image_up_m is parallel to the optical axis");
  y_cam.normalize();
  const Eigen::Vector3d x_cam = y_cam.cross(z_cam);
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear().col(0) = x_cam;
  X_BC.linear().col(1) = -y_cam;
  X_BC.linear().col(2) = -z_cam;
  X_BC.translation() = mount.position_m;
  return X_BC;
}

std::string RobotDescriptionUrdf(const GripperDimensions& g, const WorldSpec& world, const RobotDescriptionOptions& o) {
  const std::string path = o.wam_urdf_path.empty() ? DataPath("models/wam.urdf") : o.wam_urdf_path;
  if (o.arm_joint_names.size() != 7 || o.gripper_joint_names.size() != 2)
    throw BadInput("robot description: need 7 arm joint names and 2 gripper joint names, got " +
                   std::to_string(o.arm_joint_names.size()) + " and " + std::to_string(o.gripper_joint_names.size()));
  std::set<std::string> names(o.arm_joint_names.begin(), o.arm_joint_names.end());
  names.insert(o.gripper_joint_names.begin(), o.gripper_joint_names.end());
  if (names.size() != 9 || names.count("") || o.camera_frame.empty())
    throw BadInput("robot description: the joint names must be 9 distinct non-empty names and the camera frame non-empty");
  std::ifstream in(path);
  if (!in) throw BadInput(path + ": cannot read the URDF");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string urdf = buffer.str();
  for (int i = 0; i < 7; ++i) {
    const std::string from = "<joint name=\"wam_j" + std::to_string(i + 1) + "\"";
    const std::size_t at = urdf.find(from);
    if (at == std::string::npos || urdf.find(from, at + 1) != std::string::npos)
      throw BadInput(path + ": expected exactly one joint named wam_j" + std::to_string(i + 1));
    urdf.replace(at, from.size(), "<joint name=\"" + o.arm_joint_names[i] + "\"");
  }
  if (urdf.find("<link name=\"tool_plate\"") == std::string::npos) throw BadInput(path + ": no link tool_plate");
  const std::size_t end = urdf.rfind("</robot>");
  if (end == std::string::npos) throw BadInput(path + ": no </robot>");

  // The gripper exactly as sim/world.cc's GripperXml builds it.
  const double palm_h = g.palm_height_m();
  const double stroke = 0.5 * (g.opening_width_m - g.closed_width_m);
  const double finger_x = 0.5 * g.closed_width_m + 0.5 * g.finger_thickness_m;
  const double finger_z = palm_h + 0.5 * g.finger_length_m;
  std::ostringstream x;
  x << "  <!-- Generated by declutter (control/robot_description.cc) from models/gripper.json and models/world.json. -->\n";
  x << BoxLink("gripper_palm", {0, 0, 0.5 * palm_h}, {g.open_outer_width_m(), g.finger_depth_m, palm_h}, g.palm_mass_kg,
               "0.25 0.25 0.28 1");
  x << FixedJoint("gripper_palm_joint", "tool_plate", "gripper_palm", Eigen::Isometry3d::Identity());
  const char* sides[2] = {"left", "right"};
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;
    const std::string link = std::string("gripper_finger_") + sides[side];
    x << BoxLink(link, Eigen::Vector3d::Zero(), {g.finger_thickness_m, g.finger_depth_m, g.finger_length_m},
                 g.finger_mass_kg, "0.2 0.2 0.22 1");
    x << "  <joint name=\"" << o.gripper_joint_names[side] << "\" type=\"prismatic\">\n"
      << "    <parent link=\"gripper_palm\"/><child link=\"" << link << "\"/>\n"
      << "    <origin xyz=\"" << Xyz(s * finger_x, 0, finger_z) << "\" rpy=\"0 0 0\"/>\n"
      << "    <axis xyz=\"" << Xyz(s, 0, 0) << "\"/>\n"
      << "    <limit lower=\"0\" upper=\"" << Num(stroke) << "\" effort=\"" << Num(g.finger_force_limit_n)
      << "\" velocity=\"0.1\"/>\n  </joint>\n";
  }
  x << "  <link name=\"gripper_tcp\"/>\n";
  Eigen::Isometry3d X_PG = Eigen::Isometry3d::Identity();
  X_PG.translation().z() = g.tcp_from_mount_m;
  x << FixedJoint("gripper_tcp_joint", "gripper_palm", "gripper_tcp", X_PG);
  // The Kinect's optical frame, fixed in the laboratory (a small box: the sensor's body, for RViz).
  x << BoxLink(o.camera_frame, {0, 0, -0.03}, {0.28, 0.07, 0.05}, 0.0, "0.1 0.1 0.1 1");
  x << FixedJoint(o.camera_frame + "_joint", "base_link", o.camera_frame, o.camera_pose ? *o.camera_pose : CameraPoseFromMount(world.camera));
  urdf.insert(end, x.str());
  return urdf;
}

}  // namespace declutter::control
