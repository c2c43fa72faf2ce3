#include "planning/gripper_model.h"

#include "common/error.h"

namespace declutter::planning {
namespace {

std::vector<GripperPart> MakeParts(const GripperDimensions& d, double gap_m) {
  const double half_gap = 0.5 * gap_m;
  const double outer = half_gap + d.finger_thickness_m;
  const double palm_half = 0.5 * d.open_outer_width_m();  // the palm does not move with the fingers
  const double hy = 0.5 * d.finger_depth_m;
  std::vector<GripperPart> parts;
  auto add = [&](const std::string& name, Eigen::Vector3d lo, Eigen::Vector3d hi) {
    GripperPart p;
    p.name = name;
    p.box_G = Eigen::AlignedBox3d(lo, hi);
    p.solid = MakeBoxSolid(p.box_G);
    parts.push_back(std::move(p));
  };
  add("finger_left", {half_gap, -hy, -d.finger_length_m}, {outer, hy, 0.0});
  add("finger_right", {-outer, -hy, -d.finger_length_m}, {-half_gap, hy, 0.0});
  add("palm", {-palm_half, -hy, -d.tcp_from_mount_m}, {palm_half, hy, -d.finger_length_m});
  const double wrist_half = 0.5 * d.wrist_envelope_width_m;
  add("wrist", {-wrist_half, -wrist_half, -d.tcp_from_mount_m - d.wrist_envelope_height_m},
      {wrist_half, wrist_half, -d.tcp_from_mount_m});
  return parts;
}

}  // namespace

GripperModel::GripperModel(const GripperDimensions& d) : dims_(d) {
  DECLUTTER_THROW_UNLESS(d.opening_width_m > 0 && d.closed_width_m >= 0 && d.closed_width_m < d.opening_width_m,
                         "GripperModel: need 0 <= closed_width_m < opening_width_m", d.closed_width_m, d.opening_width_m);
  DECLUTTER_THROW_UNLESS(d.finger_thickness_m > 0 && d.finger_depth_m > 0 && d.finger_length_m > 0,
                         "GripperModel: finger dimensions must be > 0", d.finger_thickness_m, d.finger_depth_m,
                         d.finger_length_m);
  DECLUTTER_THROW_UNLESS(d.tcp_from_mount_m > d.finger_length_m, "GripperModel: tcp_from_mount_m must exceed finger_length_m",
                         d.tcp_from_mount_m, d.finger_length_m);
  open_ = MakeParts(d, d.opening_width_m);
  closed_ = MakeParts(d, d.closed_width_m);
}

}  // namespace declutter::planning
