#include "planning/predicates.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <set>

#include "common/error.h"
#include "common/json_reader.h"
#include "perception/polygon_2d.h"

namespace declutter::planning {
namespace {

std::string Fmt(const char* format, double a = 0, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), format, a, b, c, d);
  return buf;
}

std::string Name(const FrameGeometry& f, int i) { return "o" + std::to_string(f.objects[i].id.value()); }

PlacedSolid At(const ConvexSolid& s, const Eigen::Isometry3d& X = Eigen::Isometry3d::Identity()) {
  PlacedSolid p;
  p.solid = &s;
  p.X_BS = X;
  return p;
}

// The closed gripper's parts swept `travel_m` along the push direction, in G: +x_G, or +y_G for a
// pusher standing across the push.
std::vector<ConvexSolid> ClosedGripperPath(const GripperModel& gripper, double travel_m, bool across) {
  std::vector<ConvexSolid> path;
  for (const auto& part : gripper.closed()) {
    Eigen::AlignedBox3d b = part.box_G;
    b.max()[across ? 1 : 0] += travel_m;
    path.push_back(MakeBoxSolid(b));
  }
  return path;
}

Eigen::Isometry3d Shift(const Eigen::Vector3d& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = t;
  return X;
}

// How far the footprint of object j, shifted by s along direction k, reaches beyond the table hull
// (+ margin); negative when inside.
double TableViolation(const FrameGeometry& f, int j, int k, double s, double margin_m) {
  const Eigen::Vector2d d = f.table.To2d(f.objects[j].frame.directions_B[k]);
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& v : f.objects[j].frame.footprint)
    worst = std::max(worst, ConvexPolygonSignedDistance(v + s * d, f.table_polygon) + margin_m);
  return worst;
}

}  // namespace

void PredicateConfig::CheckRelations(const PredicateConfig& c, const ConfigPath& where) {
  if (!(c.cost_gain_per_m * c.cost_free_clearance_m <= 20))
    where.Fail("cost_gain_per_m", "must be >= 0 with gain x free clearance <= 20 (got " + std::to_string(c.cost_gain_per_m) + ")");
}

int PushCost(double d, const PredicateConfig& c) {
  if (d >= c.cost_free_clearance_m) return 1;
  const double x = c.cost_gain_per_m * (c.cost_free_clearance_m - std::max(d, 0.0));
  return std::max(1, static_cast<int>(std::ceil(std::exp(x) - 1e-9)));
}

namespace {

// How far the open gripper's approach to grasp `g` of object j stays clear of its neighbours, less
// the clearance block_grasp asks for: negative means a neighbour blocks it. A support of j (on(j, i))
// counts only when it is hit, as in BlockGraspPredicate.
// `supports[i]`: on(j, i) holds.
double GraspMargin(FrameGeometry* f, int j, const GraspGeometry& g, const std::vector<bool>& supports,
                   const PredicateConfig& c) {
  const double cutoff = c.grasp_clearance_m + 0.02;
  double margin = cutoff - c.grasp_clearance_m;
  for (int i = 0; i < static_cast<int>(f->objects.size()); ++i) {
    if (i == j) continue;
    const bool support = supports[i];
    for (const auto& sweep : f->grasp_approach_G) {
      const double d = SignedDistance(At(sweep, g.X_BG), At(f->hulls[i]), cutoff, &f->stats);
      margin = std::min(margin, support ? (d < 0 ? d : margin) : d - c.grasp_clearance_m);
    }
  }
  return margin;
}

}  // namespace

void ChooseGrasps(FrameGeometry* f, const GripperModel& gripper, const PredicateConfig& config) {
  for (int j = 0; j < static_cast<int>(f->objects.size()); ++j) {
    GraspGeometry& grasp = f->objects[j].grasp;
    if (!grasp.graspable || f->objects.size() < 2) continue;
    std::vector<bool> supports(f->objects.size(), false);
    for (std::size_t i = 0; i < f->objects.size(); ++i)
      supports[i] = static_cast<int>(i) != j && OnPredicate(*f, j, static_cast<int>(i), config).holds;
    const double margin = GraspMargin(f, j, grasp, supports, config);
    if (margin >= 0) continue;
    double best_margin = margin;
    std::optional<GraspGeometry> best;
    for (GraspGeometry& alt : AlternativeGrasps(f->objects[j].frame, f->table, gripper, config.geometry)) {
      const double m = GraspMargin(f, j, alt, supports, config);
      if (m > best_margin + 0.001) best_margin = m, best = std::move(alt);
      if (best_margin >= 0) break;
    }
    if (best) {
      grasp = std::move(*best);
      grasp.reason += Fmt(" (a neighbour blocked the first choice by %.3f m; this one leaves %.3f m)", -margin, best_margin);
    }
  }
}

FrameGeometry BuildFrameGeometry(const perception::TabletopScene& scene, const GripperModel& gripper,
                                 const PredicateConfig& config) {
  FrameGeometry f(scene.table);
  std::vector<Eigen::Vector2d> table2;
  for (const auto& p : scene.table_hull_B) table2.push_back(f.table.To2d(p));
  f.table_polygon = perception::ConvexHull2d(table2);
  if (f.table_polygon.size() < 3) f.table_polygon.clear();
  // The approach and descent sweeps are boxes in the gripper frame: built once, placed per object.
  for (const auto& part : gripper.open()) {
    Eigen::AlignedBox3d b = part.box_G;
    b.min().z() -= config.geometry.pregrasp_distance_m;
    f.grasp_approach_G.push_back(MakeBoxSolid(b));
  }
  for (const auto& part : gripper.closed()) {
    Eigen::AlignedBox3d b = part.box_G;
    b.min().z() -= config.push_descent_height_m;
    f.push_descent_G.push_back(MakeBoxSolid(b));
  }
  std::set<ObjectId> seen;
  for (const auto& o : scene.objects) {
    DECLUTTER_THROW_UNLESS(o.id.valid(), "BuildFrameGeometry: object id must be >= 0", o.id);
    DECLUTTER_THROW_UNLESS(seen.insert(o.id).second, "BuildFrameGeometry: duplicate object id", o.id);
    ObjectGeometry g;
    g.id = o.id;
    g.frame = ComputeObjectFrame(o, f.table, config.geometry);
    g.grasp = ComputeGrasp(g.frame, f.table, gripper, config.geometry);
    for (int k = 0; k < 4; ++k) g.push[k] = ComputePushStart(g.frame, k, f.table, gripper, config.geometry);
    // The object's solid: its hull (rebuilt, so that any mesh becomes a valid convex solid).
    std::vector<Eigen::Vector3d> pts = o.hull.vertices;
    if (pts.size() < 4) {
      pts = o.points_B;
      for (const auto& p : o.points_B) pts.push_back(f.table.To3d(f.table.To2d(p), 0.0));
    }
    f.hulls.push_back(MakeConvexSolid(pts));
    ++f.stats.hulls_built;
    f.objects.push_back(std::move(g));
  }
  ChooseGrasps(&f, gripper, config);
  return f;
}

Verdict OnPredicate(const FrameGeometry& f, int i, int h, const PredicateConfig& c) {
  const ObjectFrame& up = f.objects[i].frame;
  const ObjectFrame& lo = f.objects[h].frame;
  Verdict v;
  if (up.footprint.size() < 3 || lo.footprint.size() < 3 || up.footprint_area_m2 <= 0) return v;
  const auto overlap = ClipConvexPolygons(up.footprint, lo.footprint);
  const double frac = overlap.size() >= 3 ? perception::PolygonArea(overlap) / up.footprint_area_m2 : 0.0;
  if (frac < c.on_min_overlap_fraction) return v;
  const bool rests = up.bottom_height_m >= lo.top_height_m - c.on_height_tolerance_m;
  const bool higher = up.top_height_m >= lo.top_height_m + c.on_min_height_step_m;
  v.holds = rests && higher;
  v.reason = "projection overlap " + Fmt("%.2f", frac) + " of " + Name(f, i) + "'s area (>= " +
             Fmt("%.2f", c.on_min_overlap_fraction) + "); " + Name(f, i) + " lowest point " +
             Fmt("%.3f", up.bottom_height_m) + " m, top " + Fmt("%.3f", up.top_height_m) + " m; " + Name(f, h) +
             " top " + Fmt("%.3f", lo.top_height_m) + " m" + (v.holds ? "" : " (height test fails)");
  return v;
}

Verdict BlockGraspPredicate(FrameGeometry* f, const GripperModel& gripper, int i, int j, bool support,
                            const PredicateConfig& c) {
  Verdict v;
  const double clearance = support ? 0.0 : c.grasp_clearance_m;
  const auto& parts = gripper.open();
  double worst = std::numeric_limits<double>::infinity();
  int worst_part = -1;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const double d = SignedDistance(At(f->grasp_approach_G[p], f->objects[j].grasp.X_BG), At(f->hulls[i]), clearance, &f->stats);
    if (d < worst) worst = d, worst_part = static_cast<int>(p);
  }
  if (!(worst < clearance) || (support && !(worst < 0))) return v;
  // Where: at the grasp pose itself, or only on the approach?
  const double at_pose = SignedDistance(At(parts[worst_part].solid, f->objects[j].grasp.X_BG), At(f->hulls[i]),
                                        clearance, &f->stats);
  v.holds = true;
  const bool at_grasp = support ? at_pose < 0 : at_pose < clearance;
  v.reason = "open gripper " + parts[worst_part].name + (at_grasp ? " at the grasp pose" : " on the approach from the pre-grasp") +
             (worst < 0 ? " collides with " + Name(*f, i) + (support ? " (its support)" : "") + Fmt(" (depth %.3f m)", -worst)
                        : " within " + Fmt("%.3f", worst) + " m of " + Name(*f, i) + Fmt(" (< %.3f m)", c.grasp_clearance_m));
  return v;
}

namespace {

// The object's penetration of neighbour i before the push: its hull and the neighbour's touch or
// overlap by a few millimetres where the two stand flush (sensor noise). The object's sweep and the
// pusher's path beside the object's side are judged against it.
double StartPenetration(FrameGeometry* f, int i, int j, const Eigen::Isometry3d& X_i = Eigen::Isometry3d::Identity()) {
  return std::max(0.0, -SignedDistance(At(f->hulls[j]), At(f->hulls[i], X_i), 0.0, &f->stats));
}

// Where the closed gripper placed at X (the push start) hits neighbour i: at the start, on the
// descent to it, or along its path (`path_G`, `travel_m` long) deeper than the pushed object's
// penetration pen0 plus the contact tolerance (a pusher flush with the object's side slides along a
// touching neighbour as the object itself does). Empty when it is clear.
std::vector<std::string> PusherCollisions(FrameGeometry* f, const GripperModel& gripper, const Eigen::Isometry3d& X,
                                          const std::vector<ConvexSolid>& path_G, double travel_m, int i, double pen0,
                                          const PredicateConfig& c,
                                          const Eigen::Isometry3d& X_i = Eigen::Isometry3d::Identity()) {
  const auto& parts = gripper.closed();
  std::vector<std::string> why;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const double d = SignedDistance(At(parts[p].solid, X), At(f->hulls[i], X_i), 0.0, &f->stats);
    if (d < 0) {
      why.push_back("closed gripper " + parts[p].name + " at the push start collides" + Fmt(" (depth %.3f m)", -d));
      break;
    }
  }
  for (std::size_t p = 0; p < parts.size() && why.empty(); ++p) {
    const double d = SignedDistance(At(f->push_descent_G[p], X), At(f->hulls[i], X_i), 0.0, &f->stats);
    if (d < 0) why.push_back("closed gripper " + parts[p].name + Fmt(" collides on the descent from %.2f m above", c.push_descent_height_m));
  }
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const double d = SignedDistance(At(path_G[p], X), At(f->hulls[i], X_i), 0.0, &f->stats);
    if (-d > pen0 + c.contact_tolerance_m) {
      why.push_back("closed gripper " + parts[p].name + Fmt(" collides along its %.3f m path (depth %.3f m)", travel_m, -d));
      break;
    }
  }
  return why;
}

// Where the pusher stands. The closed fingers stand one behind the other along the push (the
// thesis' pusher: its 13 cm palm reaches far behind the object and leads the fingers by 2 cm, so
// the fingertips must stay push_cover_depth below the top, the palm just above it) or side by side
// across it (6 cm deep behind the object, 9 cm wide; palm flush with the fingers, so the fingertips
// may go as low as push_min_tcp_height while the wrist stays push_wrist_clearance_m above the top).
// A push tips the object over when its lowest contact, the fingertips, is higher than
// depth / (2 push_topple_friction) (depth: the object's extent along the push): the object pivots
// on its front edge before it slides. Where the contact face (the fingers' extent across the push)
// is wider or narrower than the object's side, the pusher may stand off the push line by up to half
// the difference and still press the whole narrower face through the object's centre line: a
// neighbour close to the object's side then need not block the push. And where a neighbour stands
// close behind the object, the pusher may start nearer to it (push_min_gap_m instead of
// push_gap_m). Of these placements, a clear one that does not tip the object over wins, else the
// lowest clear one; among equals the one whose start, descent and path keep the largest clearance
// to the other objects (the thesis' one, centred at push_gap_m, unless another gains 1 mm).
void ChoosePusherPlacement(FrameGeometry* f, const GripperModel& gripper, int j, int k, const PredicateConfig& c,
                           PushGeometry* push) {
  const ObjectGeometry& g = f->objects[j];
  const ObjectGeometryConfig& geo = c.geometry;
  const int n = static_cast<int>(f->objects.size());
  const Eigen::Vector3d d = push->direction_B;
  const Eigen::Vector3d up = f->table.normal_B;
  const Eigen::Vector3d lateral = up.cross(d).normalized();
  const double side_m = g.frame.ExtentAlong(k < 2 ? 2 : 0);
  const double depth_m = g.frame.ExtentAlong(k);
  const double cutoff = 0.05;
  auto clearance = [&](const Eigen::Isometry3d& X, const std::vector<ConvexSolid>& path) {
    double worst = cutoff;
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      for (std::size_t p = 0; p < path.size(); ++p) {
        worst = std::min(worst, SignedDistance(At(path[p], X), At(f->hulls[i]), worst, &f->stats));
        worst = std::min(worst, SignedDistance(At(f->push_descent_G[p], X), At(f->hulls[i]), worst, &f->stats));
      }
    }
    return worst;
  };
  auto tips_over = [&](double tcp_height_m) { return tcp_height_m > 0.5 * depth_m / geo.push_topple_friction; };
  std::vector<double> pen0(n, 0.0);
  for (int i = 0; i < n; ++i)
    if (i != j) pen0[i] = StartPenetration(f, i, j);
  std::vector<double> gaps = {push->gap_m};
  if (geo.push_min_gap_m < push->gap_m - 1e-9) gaps.push_back(geo.push_min_gap_m);
  struct Placement {
    Eigen::Isometry3d X;
    double offset_m, gap_m, tcp_height_m;
    bool across;
    int rank;  // 2: clear of every neighbour (the block_dir test) and not tipping the object over; 1: clear; 0: blocked
  };
  const double thesis_height_m = f->table.Height(push->X_BG_start.translation());
  Placement best{push->X_BG_start, 0.0, push->gap_m, thesis_height_m, false, -1};
  double best_clearance = -std::numeric_limits<double>::infinity();
  // The higher rank wins; among clear ones that tip the object, the lower (by 1 mm); else the
  // clearer (by 1 mm), in order of preference: the usual gap before the smaller one, the thesis'
  // pusher before the turned one, centred before off the line.
  auto better = [&](int rank, double height_m, double cl) {
    if (rank != best.rank) return rank > best.rank;
    if (rank == 1 && std::abs(height_m - best.tcp_height_m) > 0.001) return height_m < best.tcp_height_m;
    return cl > best_clearance + 0.001;
  };
  // The closed fingers' box: its extents along the push (behind the TCP) and across it (the contact face).
  Eigen::AlignedBox3d fingers;
  for (const auto& part : gripper.closed())
    if (part.name.rfind("finger", 0) == 0) fingers.extend(part.box_G);
  for (const double gap : gaps) {
    for (const bool across : {false, true}) {
      if (across && !geo.push_across) continue;
      const double behind_m = 0.5 * fingers.sizes()[across ? 1 : 0];
      const double face_m = fingers.sizes()[across ? 0 : 1];
      const double reach_m = std::min(0.5 * std::abs(face_m - side_m), geo.push_max_offset_m);
      std::vector<double> offsets = {0.0};
      if (reach_m >= 0.002) offsets.insert(offsets.end(), {0.5 * reach_m, -0.5 * reach_m, reach_m, -reach_m});
      // The start at the usual gap: the thesis' pose, or turned a quarter about the vertical, moved
      // to the shallower footprint's distance and down as far as the wrist allows.
      Eigen::Isometry3d X0 = push->X_BG_start;
      double height_m = thesis_height_m;
      if (across) {
        X0.linear() = Eigen::AngleAxisd(0.5 * M_PI, up).toRotationMatrix() * X0.linear();  // x_G across, y_G = d
        X0.translation() += (gripper.closed_half_width_m() - behind_m) * d;
        height_m = std::max(geo.push_min_tcp_height_m,
                            g.frame.top_height_m - gripper.dimensions().tcp_from_mount_m + geo.push_wrist_clearance_m);
        X0.translation() += (height_m - thesis_height_m) * up;
      }
      for (const double o : offsets) {
        const Eigen::Isometry3d X = Shift(o * lateral + (push->gap_m - gap) * d) * X0;
        const std::vector<ConvexSolid> path = ClosedGripperPath(gripper, gap + push->length_m, across);
        const double cl = clearance(X, path);
        bool clear = true;
        for (int i = 0; i < n && clear; ++i)
          clear = i == j || PusherCollisions(f, gripper, X, path, gap + push->length_m, i, pen0[i], c).empty();
        const int rank = clear ? (tips_over(height_m) ? 1 : 2) : 0;
        if (better(rank, height_m, cl)) {
          best_clearance = cl;
          best = {X, o, gap, height_m, across, rank};
        }
      }
    }
  }
  push->tips_over = tips_over(best.tcp_height_m);
  std::string why = push->length_reason;
  if (best.across) why += "; fingers across the push";
  if (best.offset_m != 0) why += Fmt("; pusher %.3f m off the push line", best.offset_m);
  if (best.gap_m != push->gap_m) why += Fmt("; starts %.3f m from the object", best.gap_m);
  if (best.tcp_height_m != thesis_height_m) why += Fmt("; fingertips %.3f m above the table", best.tcp_height_m);
  if (push->tips_over) why += Fmt("; may tip the object over (fingertips above %.3f m)", 0.5 * depth_m / geo.push_topple_friction);
  push->X_BG_start = best.X;
  push->lateral_offset_m = best.offset_m;
  push->across = best.across;
  push->gap_m = best.gap_m;
  SetPushLength(push->length_m, why, geo, push);
}

}  // namespace

void ComputePushes(FrameGeometry* f, const GripperModel& gripper, int j, const PredicateConfig& c,
                   const std::function<bool(int, double)>& frees_pushes) {
  ObjectGeometry& g = f->objects[j];
  const int n = static_cast<int>(f->objects.size());
  // The graspable neighbours whose grasp approach object j's hull blocks now.
  std::vector<int> blocks_grasp_of;
  for (int i = 0; i < n; ++i) {
    if (i == j || !f->objects[i].grasp.graspable) continue;
    for (const auto& sweep : f->grasp_approach_G) {
      if (SignedDistance(At(sweep, f->objects[i].grasp.X_BG), At(f->hulls[j]), c.grasp_clearance_m, &f->stats) <
          c.grasp_clearance_m) {
        blocks_grasp_of.push_back(i);
        break;
      }
    }
  }
  for (int k = 0; k < 4; ++k) {
    PushGeometry& push = g.push[k];
    const Eigen::Vector3d d = push.direction_B;
    // The push isolates the object (the domain's push effect drops every block fact involving it):
    // after s its own grasp (if it has one) is clear of the others, and its hull is clear of the
    // grasps of the others that it blocks now (and, where the caller asks, the pushes it blocks:
    // `frees_pushes`). A pushed object that is too wide to be grasped itself is pushed until it
    // frees its neighbours.
    auto clear_after = [&](double s) {
      if (frees_pushes && !frees_pushes(k, s)) return false;
      if (g.grasp.graspable) {
        const Eigen::Isometry3d X = Shift(s * d) * g.grasp.X_BG;
        for (int i = 0; i < n; ++i) {
          if (i == j) continue;
          for (const auto& sweep : f->grasp_approach_G)
            if (SignedDistance(At(sweep, X), At(f->hulls[i]), c.grasp_clearance_m, &f->stats) < c.grasp_clearance_m)
              return false;
        }
      }
      for (int i : blocks_grasp_of) {
        for (const auto& sweep : f->grasp_approach_G)
          if (SignedDistance(At(sweep, f->objects[i].grasp.X_BG), At(f->hulls[j], Shift(s * d)), c.grasp_clearance_m,
                             &f->stats) < c.grasp_clearance_m)
            return false;
      }
      return true;
    };
    const double margin = c.geometry.push_table_margin_m;
    const double start_violation = f->table_polygon.empty() ? 0.0 : std::max(0.0, TableViolation(*f, j, k, 0.0, margin));
    auto on_table = [&](double s) {
      if (f->table_polygon.empty()) return true;
      return TableViolation(*f, j, k, s, margin) <= start_violation + 1e-9;
    };
    const PushLengthChoice choice = ChoosePushLength(g.frame, k, c.geometry, clear_after, on_table);
    SetPushLength(choice.length_m, choice.reason + (frees_pushes ? " (and the pushes it blocked)" : ""), c.geometry, &push);
    push.off_table = choice.off_table;
    ChoosePusherPlacement(f, gripper, j, k, c, &push);
    // Cost: clearance of the closed gripper at the push start to the nearest other object.
    double clearance = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      for (const auto& part : gripper.closed())
        clearance = std::min(clearance, SignedDistance(At(part.solid, push.X_BG_start), At(f->hulls[i]),
                                                       c.cost_free_clearance_m, &f->stats));
    }
    push.clearance_m = clearance;
    // A push that may tip its object over costs more: the planner takes it only where nothing
    // safer clears the table.
    push.cost = PushCost(clearance, c) + (push.tips_over ? c.tip_over_cost : 0);
  }
}

PushSweeps BuildPushSweeps(FrameGeometry* f, const GripperModel& gripper, int j, int k, const PredicateConfig& c) {
  const PushGeometry& push = f->objects[j].push[k];
  PushSweeps s;
  std::vector<Eigen::Vector3d> pts = f->hulls[j].vertices;
  const std::size_t nv = pts.size();
  for (std::size_t v = 0; v < nv; ++v) pts.push_back(pts[v] + push.length_m * push.direction_B);
  s.object = MakeConvexSolid(pts);
  ++f->stats.hulls_built;
  s.path_G = ClosedGripperPath(gripper, push.gap_m + push.length_m, push.across);
  return s;
}

Verdict BlockDirPredicate(FrameGeometry* f, const GripperModel& gripper, const PushSweeps& s, int i, int j, int k,
                          const PredicateConfig& c, const Eigen::Isometry3d& X_blocker) {
  Verdict v;
  const PushGeometry& push = f->objects[j].push[k];
  const double pen0 = StartPenetration(f, i, j, X_blocker);
  std::vector<std::string> why =
      PusherCollisions(f, gripper, push.X_BG_start, s.path_G, push.gap_m + push.length_m, i, pen0, c, X_blocker);
  if (push.length_m > 0) {
    const double d1 = SignedDistance(At(s.object), At(f->hulls[i], X_blocker), 0.0, &f->stats);
    const double pen1 = std::max(0.0, -d1);
    if (pen1 > pen0 + c.contact_tolerance_m) {
      why.push_back(Fmt("swept hull over %.3f m penetrates %.3f m", push.length_m, pen1) +
                    (pen0 > 0 ? Fmt(" (%.3f m at the start)", pen0) : std::string()));
    }
  }
  if (why.empty()) return v;
  v.holds = true;
  for (std::size_t w = 0; w < why.size(); ++w) v.reason += (w ? "; " : "") + why[w];
  return v;
}

}  // namespace declutter::planning
