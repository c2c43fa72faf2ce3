#include "control/ros/markers.h"

#include <cmath>
#include <cstdio>
#include <optional>

#include "common/error.h"
#include "perception/frame_io.h"

namespace declutter::control {
namespace {

std_msgs::ColorRGBA Rgba(double r, double g, double b, double a = 1.0) {
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(r);
  c.g = static_cast<float>(g);
  c.b = static_cast<float>(b);
  c.a = static_cast<float>(a);
  return c;
}

/// A distinct colour per id (golden-angle hues, as perception's label images).
/// The object's colour in the label image and the episode pictures (perception::LabelColour).
std_msgs::ColorRGBA IdColour(int id) {
  std::uint8_t rgb[3];
  perception::LabelColour(id, rgb);
  return Rgba(rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0);
}

geometry_msgs::Point Pt(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  return q;
}

visualization_msgs::Marker Base(const std::string& ns, int id, int type, const std::string& frame_id,
                                const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.frame_locked = false;
  return m;
}

visualization_msgs::Marker Arrow(const std::string& ns, int id, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                 double shaft_m, const std_msgs::ColorRGBA& colour, const std::string& frame_id,
                                 const ros::Time& stamp) {
  visualization_msgs::Marker m = Base(ns, id, visualization_msgs::Marker::ARROW, frame_id, stamp);
  m.points = {Pt(from), Pt(to)};
  m.scale.x = shaft_m;
  m.scale.y = 2.0 * shaft_m;
  m.scale.z = 0.3 * (to - from).norm() + 1e-3;
  m.color = colour;
  return m;
}

visualization_msgs::Marker Text(const std::string& ns, int id, const Eigen::Vector3d& at, const std::string& text,
                                double height_m, const std::string& frame_id, const ros::Time& stamp) {
  visualization_msgs::Marker m = Base(ns, id, visualization_msgs::Marker::TEXT_VIEW_FACING, frame_id, stamp);
  m.pose.position = Pt(at);
  m.scale.z = height_m;
  m.color = Rgba(1, 1, 1);
  m.text = text;
  return m;
}

bool GraspBlocked(const planning::SymbolicState& state, const std::string& name) {
  for (const planning::Fact& f : state.facts)
    if (f.atom.predicate == "block_grasp" && f.atom.args.size() == 2 && f.atom.args[1] == name) return true;
  return false;
}

bool PushBlocked(const planning::SymbolicState& state, const std::string& name, const std::string& dir) {
  for (const planning::Fact& f : state.facts)
    if (f.atom.predicate == "block_dir" && f.atom.args.size() == 3 && f.atom.args[1] == name && f.atom.args[2] == dir)
      return true;
  return false;
}

}  // namespace

visualization_msgs::MarkerArray StepMarkers(const perception::TabletopScene& scene, const planning::SymbolicState& state,
                                            const Action* chosen, const std::string& frame_id, const ros::Time& stamp) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame_id;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  const std_msgs::ColorRGBA free = Rgba(0.1, 0.85, 0.2, 0.9), blocked = Rgba(0.9, 0.1, 0.1, 0.9);
  for (const perception::TabletopObject& o : scene.objects) {
    const int id = static_cast<int>(o.id.value());
    visualization_msgs::Marker pts = Base("segments", id, visualization_msgs::Marker::POINTS, frame_id, stamp);
    pts.scale.x = pts.scale.y = 0.004;
    pts.color = IdColour(id);
    // At most about 3000 points per object: enough to see the segment, light on the wire.
    const std::size_t stride = o.points_B.size() / 3000 + 1;
    for (std::size_t i = 0; i < o.points_B.size(); i += stride) pts.points.push_back(Pt(o.points_B[i]));
    out.markers.push_back(pts);
    Eigen::Vector3d top = o.centroid_B;
    for (const Eigen::Vector3d& p : o.points_B) top.z() = std::max(top.z(), p.z());
    out.markers.push_back(Text("labels", id, top + Eigen::Vector3d(0, 0, 0.06), planning::ObjectName(o.id), 0.03, frame_id, stamp));
  }
  const std::vector<std::string>& dirs = planning::DirectionNames();
  for (const planning::SymbolicObject& so : state.objects) {
    const int id = static_cast<int>(so.id.value());
    const planning::GraspGeometry& g = so.geometry.grasp;
    const bool grasp_free = g.graspable && !GraspBlocked(state, so.name);
    out.markers.push_back(Arrow("grasps", id, g.X_BG_pregrasp.translation(), g.X_BG.translation(), 0.006,
                                grasp_free ? free : blocked, frame_id, stamp));
    for (int k = 0; k < 4; ++k) {
      const planning::PushGeometry& p = so.geometry.push[k];
      const bool push_free = !p.off_table && !PushBlocked(state, so.name, dirs[k]);
      const Eigen::Vector3d from = so.geometry.frame.center_B + Eigen::Vector3d(0, 0, 0.01);
      const Eigen::Vector3d to = from + std::max(p.length_m, 0.005) * p.direction_B;
      out.markers.push_back(Arrow("pushes", 4 * id + k, from, to, 0.004, push_free ? free : blocked, frame_id, stamp));
      char text[64];
      std::snprintf(text, sizeof text, "%s %.1f cm", dirs[k].c_str(), 100.0 * p.length_m);
      out.markers.push_back(Text("push_lengths", 4 * id + k, to + Eigen::Vector3d(0, 0, 0.015), text, 0.015, frame_id, stamp));
    }
  }
  if (chosen) {
    Eigen::Vector3d at = scene.table_hull_B.empty() ? Eigen::Vector3d(0.65, 0, 0) : Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : scene.table_hull_B) at += p / static_cast<double>(scene.table_hull_B.size());
    out.markers.push_back(Text("chosen", 0, at + Eigen::Vector3d(0, 0, 0.35), chosen->Text(), 0.05, frame_id, stamp));
    for (const planning::SymbolicObject& so : state.objects) {
      if (so.id != chosen->object) continue;
      const Eigen::Vector3d c = so.geometry.frame.center_B;
      Eigen::Vector3d from = c + Eigen::Vector3d(0, 0, 0.02);
      Eigen::Vector3d to = from + std::max(chosen->length_m, 0.02) * chosen->direction_B;
      if (chosen->is_grasp()) {
        from = so.geometry.grasp.X_BG_pregrasp.translation() + Eigen::Vector3d(0, 0, 0.1);
        to = so.geometry.grasp.X_BG.translation();
      }
      out.markers.push_back(Arrow("chosen", 1, from, to, 0.012, Rgba(1.0, 0.85, 0.0), frame_id, stamp));
    }
  }
  return out;
}

}  // namespace declutter::control

#include <sstream>

namespace declutter::control {

StepMarkerPublisher::StepMarkerPublisher(const std::string& topic, std::string frame_id)
    : pub_(nh_.advertise<visualization_msgs::MarkerArray>(topic, 10, /*latch=*/true)), frame_id_(std::move(frame_id)) {}

void StepMarkerPublisher::OnStep(const StepArtifacts& a) {
  if (!a.scene || !a.state) return;
  std::optional<Action> chosen;
  if (!a.chosen_action.empty()) {
    // "(push o3 dir1)" -> {push, [o3, dir1]}
    std::string text = a.chosen_action;
    for (char& ch : text)
      if (ch == '(' || ch == ')') ch = ' ';
    std::istringstream in(text);
    pddl::PlanStep step;
    in >> step.action;
    for (std::string arg; in >> arg;) step.args.push_back(arg);
    try {
      chosen = ActionFromPlanStep(step, *a.state);
    } catch (const BadInput&) {
      chosen.reset();  // not an action of this state: show no chosen arrow
    }
  }
  pub_.publish(StepMarkers(*a.scene, *a.state, chosen ? &*chosen : nullptr, frame_id_, ros::Time::now()));
  ++published_;
}

}  // namespace declutter::control
