#include "planning/state_drawing.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "common/draw.h"
#include "perception/polygon_2d.h"

namespace declutter::planning {
namespace {

constexpr Color kHighlight{220, 0, 200};  // the chosen action

struct View {
  double pixel_m = 0.002;
  Eigen::Vector2d max_xy;  // top-left corner in table 2-D coordinates (max x, max y)
  Eigen::Vector2d ToPixel(const Eigen::Vector2d& xy) const {
    return {(max_xy.y() - xy.y()) / pixel_m, (max_xy.x() - xy.x()) / pixel_m};
  }
};

Color ObjectColor(int i) {
  static const Color kColors[] = {{120, 160, 230}, {240, 190, 90}, {140, 210, 140}, {200, 150, 220},
                                  {230, 140, 140}, {130, 210, 210}, {200, 200, 120}, {180, 180, 180}};
  return kColors[i % 8];
}

}  // namespace

RgbImage DrawStateTopView(const perception::TabletopScene& scene, const SymbolicState& st, const GripperModel& gripper,
                          double pixel_m, const std::string& highlight_action) {
  const TableFrame table(scene.table);
  // The view covers the objects and their pushes (the table may be much larger).
  Eigen::AlignedBox2d bounds;
  for (const auto& o : st.objects) {
    for (const auto& v : o.geometry.frame.footprint) bounds.extend(v);
    for (const auto& p : o.geometry.push) {
      bounds.extend(table.To2d(p.X_BG_start.translation()));
      bounds.extend(table.To2d(p.X_BG_end.translation()));
    }
  }
  if (bounds.isEmpty())
    for (const auto& p : scene.table_hull_B) bounds.extend(table.To2d(p));
  if (bounds.isEmpty()) bounds.extend(Eigen::Vector2d(0, 0));
  const double margin = 0.08;
  View view;
  view.pixel_m = pixel_m;
  view.max_xy = bounds.max() + Eigen::Vector2d::Constant(margin);
  const Eigen::Vector2d size = bounds.sizes() + Eigen::Vector2d::Constant(2 * margin);
  const int width = std::min(4000, static_cast<int>(std::ceil(size.y() / pixel_m)));
  const int height = std::min(4000, static_cast<int>(std::ceil(size.x() / pixel_m)) + 24);
  RgbImage im(width, height, 255, 255, 255);
  auto px = [&](const Eigen::Vector3d& p_B) { return view.ToPixel(table.To2d(p_B)); };
  auto px2 = [&](const Eigen::Vector2d& xy) { return view.ToPixel(xy); };

  std::vector<Eigen::Vector2d> hull;
  for (const auto& p : scene.table_hull_B) hull.push_back(px(p));
  FillPolygon(&im, hull, colors::kLightGray);
  DrawPolygon(&im, hull, colors::kGray, 2);

  std::set<std::string> grasp_blocked;
  std::map<std::pair<std::string, std::string>, std::string> dir_blockers;  // (object, dir) -> "o1,o2"
  for (const auto& f : st.facts) {
    if (f.atom.predicate == "block_grasp") grasp_blocked.insert(f.atom.args[1]);
    if (f.atom.predicate == "block_dir") {
      auto& s = dir_blockers[{f.atom.args[1], f.atom.args[2]}];
      const std::string who = f.atom.args[0] == f.atom.args[1] ? "T" : f.atom.args[0];
      s += (s.empty() ? "" : ",") + who;
    }
  }
  for (std::size_t i = 0; i < st.objects.size(); ++i) {
    std::vector<Eigen::Vector2d> fp;
    for (const auto& v : st.objects[i].geometry.frame.footprint) fp.push_back(px2(v));
    FillPolygon(&im, fp, ObjectColor(static_cast<int>(i)));
    DrawPolygon(&im, fp, colors::kBlack, 1);
  }
  for (const auto& o : st.objects) {
    const auto& g = o.geometry;
    // Grasp: outline of the open gripper's parts at the grasp pose.
    const Color gc = grasp_blocked.count(o.name) ? colors::kRed : colors::kGreen;
    for (const auto& part : gripper.open()) {
      std::vector<Eigen::Vector2d> corners;
      for (int k = 0; k < 8; ++k)
        corners.push_back(px(g.grasp.X_BG * part.box_G.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k))));
      const auto outline = perception::ConvexHull2d(corners);
      if (part.name != "palm" && part.name != "wrist") DrawPolygon(&im, outline, gc, 2);
      if (highlight_action == "(grasp " + o.name + ")") DrawPolygon(&im, outline, kHighlight, 4);
    }
    // Pushes: arrows from the pusher's start, along the push, as long as the pusher travels.
    for (int k = 0; k < 4; ++k) {
      const auto& p = g.push[k];
      const std::string& dir = DirectionNames()[k];
      const auto it = dir_blockers.find({o.name, dir});
      const bool blocked = it != dir_blockers.end();
      const Eigen::Vector2d a = px(p.X_BG_start.translation());
      const Eigen::Vector2d b = px(p.X_BG_end.translation());
      DrawArrow(&im, a, b, blocked ? colors::kRed : colors::kBlue, blocked ? 2 : 1, 7);
      if (highlight_action == "(push " + o.name + " " + dir + ")") DrawArrow(&im, a, b, kHighlight, 4, 12);
      char label[64];
      std::snprintf(label, sizeof(label), "%d", static_cast<int>(std::lround(100 * p.length_m)));
      std::string text = label;
      if (blocked) text += " " + it->second;
      const Eigen::Vector2d dir_px = (b - a).norm() > 1e-9 ? (b - a).normalized() : Eigen::Vector2d(1, 0);
      const Eigen::Vector2d at = a - 10.0 * dir_px;
      const Eigen::Vector2i ts = TextSize(text);
      DrawText(&im, static_cast<int>(at.x() - ts.x() / 2), static_cast<int>(at.y() - ts.y() / 2), text,
               blocked ? colors::kRed : colors::kBlue);
    }
    const Eigen::Vector2d c = px(g.frame.center_B);
    const Eigen::Vector2i ts = TextSize(o.name, 2);
    DrawText(&im, static_cast<int>(c.x() - ts.x() / 2), static_cast<int>(c.y() - ts.y() / 2), o.name, colors::kBlack, 2);
  }
  DrawText(&im, 4, height - 18, "x up, y left. grasp green/red. push: length cm, red = blocked by (T = table)",
           colors::kBlack);
  if (!highlight_action.empty()) DrawText(&im, 4, 4, "chosen: " + highlight_action, kHighlight, 2);
  return im;
}


}  // namespace declutter::planning
