#include "planning/state_drawing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "perception/polygon_2d.h"

namespace declutter::planning {
namespace {

constexpr Color kHighlight{200, 0, 190};   // the chosen action
constexpr Color kDisturbed{255, 120, 0};   // moved by the previous action
constexpr Color kFree{30, 150, 60};        // a free grasp
constexpr Color kBlocked{210, 30, 30};     // a blocked grasp or push
constexpr Color kPush{50, 90, 210};        // a free push
constexpr Color kTable{232, 232, 232};
constexpr Color kTableEdge{170, 170, 170};
constexpr Color kText{20, 20, 20};

int DirNumber(const std::string& dir) { return dir.size() == 4 ? dir[3] - '0' : 0; }

}  // namespace

std::vector<BlockedAction> BlockedActions(const SymbolicState& st) {
  std::vector<BlockedAction> out;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  auto entry = [&](const std::string& object, const std::string& action) -> BlockedAction& {
    const auto key = std::make_pair(object, action);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, out.size()).first;
      out.push_back({object, action, {}});
    }
    return out[it->second];
  };
  for (const auto& f : st.facts) {
    const auto& a = f.atom.args;
    if (f.atom.predicate == "block_grasp" && a.size() == 2) entry(a[1], "grasp").blockers.push_back(a[0]);
    if (f.atom.predicate == "block_dir" && a.size() == 3)
      entry(a[1], a[2]).blockers.push_back(a[0] == a[1] ? "table" : a[0]);
  }
  // Object order of the state, then grasp before dir1..dir4.
  std::map<std::string, int> order;
  for (std::size_t i = 0; i < st.objects.size(); ++i) order[st.objects[i].name] = static_cast<int>(i);
  std::stable_sort(out.begin(), out.end(), [&](const BlockedAction& l, const BlockedAction& r) {
    const int ol = order.count(l.object) ? order[l.object] : 1 << 20, orr = order.count(r.object) ? order[r.object] : 1 << 20;
    if (ol != orr) return ol < orr;
    return (l.action == "grasp" ? 0 : DirNumber(l.action)) < (r.action == "grasp" ? 0 : DirNumber(r.action));
  });
  return out;
}

TopViewMap DrawStateTopView(const perception::TabletopScene& scene, const SymbolicState& st, const GripperModel& gripper,
                            Canvas* canvas, double x0, double y0, double w, double h, const TopViewOptions& options) {
  const TableFrame table(scene.table);
  // The view covers the objects and their pushes (the table may be much larger), at least 30 cm.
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
  const Eigen::Vector2d centre = bounds.center();
  Eigen::Vector2d half = 0.5 * bounds.sizes() + Eigen::Vector2d::Constant(0.03);
  half = half.cwiseMax(Eigen::Vector2d::Constant(0.15));
  // Image right = -y of the table frame, image down = -x. Fit both extents into the rectangle.
  const double pad = 4;
  const double scale = std::min((w - 2 * pad) / (2 * half.y()), (h - 2 * pad) / (2 * half.x()));  // px per metre
  TopViewMap map;
  map.centre_xy = centre;
  map.mid = Eigen::Vector2d(x0 + w / 2, y0 + h / 2);
  map.px_per_m = scale;
  auto px2 = [&](const Eigen::Vector2d& xy) { return map.ToCanvas(xy); };
  auto px = [&](const Eigen::Vector3d& p_B) { return px2(table.To2d(p_B)); };

  canvas->PushClip(x0, y0, w, h);
  const Color white = colors::kWhite;
  canvas->Rect(x0, y0, w, h, &white, nullptr);
  std::vector<Eigen::Vector2d> hull;
  for (const auto& p : scene.table_hull_B) hull.push_back(px(p));
  canvas->Polygon(hull, &kTable, &kTableEdge, 1.5);

  std::map<std::pair<std::string, std::string>, bool> blocked;
  for (const auto& b : BlockedActions(st)) blocked[{b.object, b.action}] = true;

  // Footprints in their id colour.
  for (const auto& o : st.objects) {
    std::vector<Eigen::Vector2d> fp;
    for (const auto& v : o.geometry.frame.footprint) fp.push_back(px2(v));
    const Color c = IdColor(o.id.value());
    const Color edge{60, 60, 60};
    canvas->Polygon(fp, &c, &edge, 1.0, 0.85);
    if (options.disturbed_ids.count(o.id.value())) canvas->Polygon(fp, nullptr, &kDisturbed, 3.0);
  }
  // Grasps and pushes.
  for (const auto& o : st.objects) {
    const auto& g = o.geometry;
    const bool grasp_blocked = blocked.count({o.name, "grasp"}) > 0;
    const bool chosen_grasp = options.highlight_action == "(grasp " + o.name + ")";
    for (const auto& part : gripper.open()) {
      if (part.name == "palm" || part.name == "wrist") continue;
      std::vector<Eigen::Vector2d> corners;
      for (int k = 0; k < 8; ++k)
        corners.push_back(px(g.grasp.X_BG * part.box_G.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k))));
      const auto outline = perception::ConvexHull2d(corners);
      if (chosen_grasp) canvas->Polygon(outline, nullptr, &kHighlight, 3.5);
      canvas->Polygon(outline, nullptr, grasp_blocked ? &kBlocked : &kFree, 1.5);
    }
    for (int k = 0; k < 4; ++k) {
      const auto& p = g.push[k];
      const std::string& dir = DirectionNames()[k];
      const bool is_blocked = blocked.count({o.name, dir}) > 0;
      const Eigen::Vector2d a = px(p.X_BG_start.translation());
      const Eigen::Vector2d b = px(p.X_BG_end.translation());
      if (options.highlight_action == "(push " + o.name + " " + dir + ")") canvas->Arrow(a, b, kHighlight, 4.0, 13);
      canvas->Arrow(a, b, is_blocked ? kBlocked : kPush, is_blocked ? 1.6 : 1.0, 7);
      if (is_blocked) {
        // Numbered at the pusher's start; the list beside the view names the blockers.
        const Eigen::Vector2d d = (b - a).norm() > 1e-9 ? (b - a).normalized() : Eigen::Vector2d(1, 0);
        const Eigen::Vector2d at = a - 7.0 * d;
        canvas->Text(at.x(), at.y() - Canvas::LineHeight(options.font_px * 0.8) / 2, std::to_string(k + 1),
                     options.font_px * 0.8, kBlocked, TextAlign::kCenter, true, true);
      }
    }
  }
  // Ids last, on top.
  for (const auto& o : st.objects) {
    const Eigen::Vector2d c = px(o.geometry.frame.center_B);
    canvas->Text(c.x(), c.y() - Canvas::LineHeight(options.font_px) / 2, o.name, options.font_px, kText,
                 TextAlign::kCenter, true, true);
  }
  // Scale bar: 10 cm.
  const double bar = 0.10 * scale;
  const Eigen::Vector2d s0(x0 + 8, y0 + h - 10);
  canvas->Line(s0, s0 + Eigen::Vector2d(bar, 0), kText, 2.0);
  canvas->Line(s0 + Eigen::Vector2d(0, -4), s0 + Eigen::Vector2d(0, 4), kText, 1.0);
  canvas->Line(s0 + Eigen::Vector2d(bar, -4), s0 + Eigen::Vector2d(bar, 4), kText, 1.0);
  canvas->Text(s0.x() + bar + 4, s0.y() - Canvas::LineHeight(10) / 2, "10 cm", 10, kText);
  canvas->PopClip();
  return map;
}

RgbImage DrawStateTopView(const perception::TabletopScene& scene, const SymbolicState& state,
                          const GripperModel& gripper, int width, int height, const TopViewOptions& options) {
  Canvas canvas = Canvas::Raster(width, height);
  DrawStateTopView(scene, state, gripper, &canvas, 0, 0, width, height, options);
  return canvas.ToRgbImage();
}

}  // namespace declutter::planning
