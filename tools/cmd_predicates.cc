// `declutter predicates SCENE [--ground-truth] --out DIR`: the symbolic state of a scene, printed
// with the reason behind every fact, plus a top-view picture of the geometry behind it.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "common/draw.h"
#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/json_reader.h"
#include "common/png_io.h"
#include "perception/polygon_2d.h"
#include "planning/symbolic_state.h"
#include "sim/ground_truth.h"
#include "sim/scene_io.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter predicates SCENE --ground-truth --out DIR [--config FILE] [--pixel-m M]\n"
    "\n"
    "Computes the symbolic state of a scene file (thesis §3.3): the facts on, block_grasp and\n"
    "block_dir with the check behind each, the push lengths and costs, and prints them.\n"
    "Self-facts: (block_grasp o o) = o cannot be grasped at all (too wide or too low);\n"
    "(block_dir o o dK) = pushing o along dK would leave it off the table.\n"
    "\n"
    "options:\n"
    "  --ground-truth   build the tabletop scene from the scene's true shapes and poses\n"
    "                   (sim/ground_truth.h) instead of rendering and segmenting a Kinect frame.\n"
    "                   Required for now: the depth path needs the renderer, which is not in this build.\n"
    "  --out DIR        write DIR/facts.txt (the listing), DIR/problem.pddl (the PDDL problem)\n"
    "                   and DIR/top_view.png; DIR is created if missing (required)\n"
    "  --config FILE    predicate parameters (JSON, planning/predicates.h PredicateConfig;\n"
    "                   default: the built-in thesis values)\n"
    "  --pixel-m M      top-view resolution in metres per pixel (default 0.001)\n"
    "\n"
    "top view (x of the robot base up, y to the left): the table hull, each object's footprint\n"
    "with its name, its grasp (the open gripper's outline: green, red when blocked), and its four\n"
    "push arrows (dir1..dir4) from the pusher's start, labelled with the push length in cm; red\n"
    "when blocked, labelled with the blockers ('T' = off the table).\n"
    "\n"
    "exit codes: 0 ok, 2 bad input (scene, config, options), 6 depth path unavailable.\n"
    "\n"
    "example:\n"
    "  declutter predicates scenes/thesis_fig1_5.json --ground-truth --out /tmp/pred\n";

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

RgbImage DrawTopView(const perception::TabletopScene& scene, const planning::SymbolicState& st,
                     const planning::GripperModel& gripper, double pixel_m) {
  const planning::TableFrame table(scene.table);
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
      if (part.name != "palm") DrawPolygon(&im, outline, gc, 2);
    }
    // Pushes: arrows from the pusher's start, along the push, as long as the pusher travels.
    for (int k = 0; k < 4; ++k) {
      const auto& p = g.push[k];
      const std::string& dir = planning::DirectionNames()[k];
      const auto it = dir_blockers.find({o.name, dir});
      const bool blocked = it != dir_blockers.end();
      const Eigen::Vector2d a = px(p.X_BG_start.translation());
      const Eigen::Vector2d b = px(p.X_BG_end.translation());
      DrawArrow(&im, a, b, blocked ? colors::kRed : colors::kBlue, blocked ? 2 : 1, 7);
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
  return im;
}

int RunPredicates(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"ground-truth", false}, {"out", true}, {"config", true}, {"pixel-m", true}}, "predicates");
  args.RequirePositional(1, "one scene file");
  const std::string out = args.RequiredStr("out");
  const double pixel_m = args.Double("pixel-m", 0.001);
  if (!(pixel_m >= 1e-4 && pixel_m <= 0.05)) throw BadInput("predicates: --pixel-m must be in [0.0001, 0.05]");
  planning::PredicateConfig config;
  if (args.Has("config")) {
    const std::string path = args.Str("config", "");
    config = planning::PredicateConfigFromJson(LoadJsonFile(path), path);
  }
  const sim::Scene scene = sim::LoadScene(args.positional()[0]);
  if (!args.Has("ground-truth")) {
    std::fprintf(stderr,
                 "declutter predicates: the depth path (render + segment) is not available in this build; "
                 "use --ground-truth\n");
    return static_cast<int>(ExitCode::kUnavailable);
  }
  const perception::TabletopScene tabletop = sim::GroundTruthTabletopScene(scene);
  const planning::GripperModel gripper(DefaultGripperDimensions());
  const planning::SymbolicState st = planning::ComputeSymbolicState(tabletop, gripper, config);
  const std::string listing = planning::FormatState(st);
  std::printf("%s", listing.c_str());
  std::filesystem::create_directories(out);
  WriteTextFile(out + "/facts.txt", listing);
  WriteTextFile(out + "/problem.pddl", planning::WriteProblemPddl(planning::ToProblem(st, scene.name.empty() ? "table_clearing" : scene.name)));
  WritePngRgb(out + "/top_view.png", DrawTopView(tabletop, st, gripper, pixel_m));
  std::printf("wrote %s/facts.txt, %s/problem.pddl, %s/top_view.png\n", out.c_str(), out.c_str(), out.c_str());
  return 0;
}

const bool kRegistered =
    RegisterCommand({"predicates", "symbolic state (facts with reasons) of a scene, with a top view", kHelp, &RunPredicates});

}  // namespace
}  // namespace declutter::tools
