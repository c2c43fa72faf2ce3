// `declutter bench perception`: segmentation accuracy against ground truth and per-stage times over
// seeded random scenes.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/rng.h"
#include "common/world_spec.h"
#include "common/stats.h"
#include "perception/polygon_2d.h"
#include "common/gripper_dimensions.h"
#include "perception/tabletop.h"
#include "planning/object_geometry.h"
#include "sim/scene_geometry.h"
#include "sim/kinect.h"
#include "sim/scene_generator.h"
#include "tools/cli.h"
#include "tools/perception_run.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench perception [--count N] [--objects A..B] [--seed S] [--config FILE] [--kinect FILE] [--no-noise]\n"
    "                                  [--failures]\n"
    "\n"
    "Generates N seeded random scenes (sim scene generator) with A..B objects each, renders each one's\n"
    "synthetic Kinect frame (noise on), segments it and compares the segments with the object-id image.\n"
    "Prints the fraction of objects matched with IoU >= 0.7 (target >= 90%), over- and under-\n"
    "segmentation counts, the footprint errors of the matched objects (their oriented box on the table\n"
    "against the true box: length, width and yaw; target: median size error < 3 mm), and the time of\n"
    "every pipeline stage (median, p10-p90 spread, share of the total) over all scenes and over the\n"
    "scenes with the most objects (target: <= 100 ms per frame for a 10-object scene, all stages, one\n"
    "core). It also prints the grasp-width calibration: the closing extent the grasp check measures on\n"
    "each matched object (the narrower side of its object frame, planning::ComputeObjectFrame) minus\n"
    "its true narrow horizontal side, by where it stands on the table (median, p95, p99), against the\n"
    "grasp check's margin (opening - grasp_width_margin_m) and the fingers' fit clearance.\n"
    "\n"
    "options:\n"
    "  --count N        number of scenes (default 50)\n"
    "  --objects A..B   objects per scene, drawn uniformly (default 3..10)\n"
    "  --seed S         master seed: scene seeds and noise seeds are drawn from it (default 0)\n"
    "  --config FILE    segmentation config JSON (default: built-in defaults)\n"
    "  --kinect FILE    synthetic Kinect config JSON, e.g. {\"noise\": {\"lateral_noise\": false}} (default:\n"
    "                   built-in defaults, noise on)\n"
    "  --object-set SET default (the generator's generic mix) | thesis (the thesis' lab objects)\n"
    "  --no-noise       clean depth\n"
    "  --failures       list every object not matched and every segment merging objects, per scene: the\n"
    "                   true object (shape, size, what it stands on, the widest rim of its support that\n"
    "                   stays visible beside it), its IoU and the segments holding its points; then how\n"
    "                   many of the unmatched objects are in flush stacks (an object on a box whose long\n"
    "                   sides run within 5 mm of the box's: one plane from the table up, the depth image\n"
    "                   of a short box standing flush against a taller one) and the accuracy over the\n"
    "                   other objects\n"
    "\n"
    "example:\n"
    "  declutter bench perception --count 50 --objects 3..10 --seed 0\n"
    "  declutter bench perception --count 50 --seed 7 --failures\n";

/// A settled random clutter scene of `n` objects (sim scene generator, the set's defaults).
sim::GeneratorResult GenerateBenchScene(int n, std::uint64_t seed, sim::ObjectSet set) {
  sim::GeneratorConfig config = sim::GeneratorDefaults(set);
  config.num_objects = n;
  return sim::GenerateScene(config, seed, DefaultWorldSpec());
}

/// Where on the table an object stands, for the grasp-width calibration: the band nearest the robot
/// (and the camera's oblique view of the near edge), the middle, the far band.
enum Zone { kNear, kMiddle, kFar, kZones };
const char* const kZoneNames[kZones] = {"near edge (x < 0.45 m)", "middle", "far edge (x > 0.65 m)"};
Zone ZoneOf(const sim::SceneObject& o) {
  return o.position_m.x() < 0.45 ? kNear : o.position_m.x() > 0.65 ? kFar : kMiddle;
}


/// Horizontal footprint (convex, counter-clockwise) and height range of a scene object.
struct ObjectExtent {
  std::vector<Eigen::Vector2d> footprint;
  double bottom_m = 0, top_m = 0;
};

ObjectExtent ExtentOf(const sim::SceneObject& o) {
  std::vector<Eigen::Vector3d> corners;
  const Eigen::Isometry3d X_BO = o.X_BO();
  if (o.shape == sim::ShapeType::kBox) {
    for (int i = 0; i < 8; ++i)
      corners.push_back(X_BO * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * o.size_m.x(), (i & 2 ? 0.5 : -0.5) * o.size_m.y(),
                                               (i & 4 ? 0.5 : -0.5) * o.size_m.z()));
  } else {
    for (int i = 0; i < 48; ++i) {
      const double a = 2 * M_PI * (i % 24) / 24.0;
      corners.push_back(X_BO * Eigen::Vector3d(o.radius_m * std::cos(a), o.radius_m * std::sin(a), (i < 24 ? -0.5 : 0.5) * o.height_m));
    }
  }
  ObjectExtent e;
  e.bottom_m = std::numeric_limits<double>::infinity();
  e.top_m = -e.bottom_m;
  std::vector<Eigen::Vector2d> flat;
  for (const Eigen::Vector3d& c : corners) {
    flat.push_back(c.head<2>());
    e.bottom_m = std::min(e.bottom_m, c.z());
    e.top_m = std::max(e.top_m, c.z());
  }
  e.footprint = perception::ConvexHull2d(flat);
  return e;
}

/// How far the vertices of `a` reach outside the convex polygon `b` [m] (0 if `a` lies inside `b`).
double ReachOutside(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  double reach = 0;
  for (const Eigen::Vector2d& p : a)
    if (!perception::InsideConvexPolygon(b, p)) reach = std::max(reach, perception::DistanceToBoundary(b, p));
  return reach;
}

/// One object resting on another, with how much of the lower one's rim stays visible beside the upper
/// one (`ledge_m`) and how far the upper one reaches beyond it (`overhang_m`).
struct StackPair {
  int upper = -1, lower = -1;  // indices into scene.objects
  double ledge_m = 0, overhang_m = 0;
  double side_offset_m = 0;    // the larger distance between the two objects' long sides, across the lower box
  /// The upper object's long sides run within kFlushMaxM of the lower box's (same width, aligned): the
  /// side faces are one plane from the table to the top, the lower box's top shows only at its ends,
  /// and the depth image is that of a short box standing flush against a taller one.
  bool flush = false;
};
constexpr double kFlushMaxM = 0.005;

std::vector<StackPair> FindStacks(const sim::Scene& scene, const std::vector<ObjectExtent>& extents) {
  std::vector<StackPair> pairs;
  const double table_z = scene.world.table.top_z_m;
  for (std::size_t u = 0; u < extents.size(); ++u) {
    if (extents[u].bottom_m < table_z + 0.005) continue;  // stands on the table
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : extents[u].footprint) centre += p;
    centre /= static_cast<double>(extents[u].footprint.size());
    int best = -1;
    double best_step = 0.015;
    for (std::size_t l = 0; l < extents.size(); ++l) {
      if (l == u) continue;
      const double step = std::abs(extents[u].bottom_m - extents[l].top_m);
      if (step < best_step && perception::InsideConvexPolygon(extents[l].footprint, centre)) best_step = step, best = static_cast<int>(l);
    }
    if (best < 0) continue;
    StackPair p;
    p.upper = static_cast<int>(u);
    p.lower = best;
    p.ledge_m = ReachOutside(extents[best].footprint, extents[u].footprint);
    p.overhang_m = ReachOutside(extents[u].footprint, extents[best].footprint);
    const sim::SceneObject& lower = scene.objects[best];
    if (lower.shape == sim::ShapeType::kBox) {
      // Across the lower box: its shorter horizontal axis.
      const Eigen::Matrix3d R = lower.orientation.toRotationMatrix();
      int axis = -1;
      double shortest = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (std::abs(R(2, a)) > 0.7) continue;  // the vertical axis
        if (lower.size_m[a] < shortest) shortest = lower.size_m[a], axis = a;
      }
      if (axis >= 0) {
        const Eigen::Vector2d across = R.col(axis).head<2>().normalized();
        const auto interval = [&](const std::vector<Eigen::Vector2d>& polygon) {
          double lo = std::numeric_limits<double>::infinity(), hi = -lo;
          for (const Eigen::Vector2d& q : polygon) lo = std::min(lo, across.dot(q)), hi = std::max(hi, across.dot(q));
          return std::make_pair(lo, hi);
        };
        const auto [ul, uh] = interval(extents[u].footprint);
        const auto [ll, lh] = interval(extents[best].footprint);
        p.side_offset_m = std::max(std::abs(ul - ll), std::abs(uh - lh));
        p.flush = p.side_offset_m <= kFlushMaxM;
      }
    }
    pairs.push_back(p);
  }
  return pairs;
}

std::string Describe(const sim::SceneObject& o) {
  char text[96];
  if (o.shape == sim::ShapeType::kBox)
    std::snprintf(text, sizeof text, "box %.0fx%.0fx%.0f mm", 1e3 * o.size_m.x(), 1e3 * o.size_m.y(), 1e3 * o.size_m.z());
  else
    std::snprintf(text, sizeof text, "cylinder r %.0f h %.0f mm", 1e3 * o.radius_m, 1e3 * o.height_m);
  return text;
}

/// Counts of the failure listing (see --failures).
struct FailureCounts {
  int unmatched = 0;             // counted objects not matched
  int unmatched_flush = 0;       // of those, part of a flush stack
  int objects_in_flush = 0;      // counted objects that are part of a flush stack
  int matched_outside_flush = 0;  // matched objects not part of one
};

/// Prints the unmatched objects and the merging segments of one scene (see --failures).
void PrintFailures(int index, std::uint64_t scene_seed, std::uint64_t noise_seed, const sim::Scene& scene, const PerceptionRun& run, FailureCounts* counts) {
  const perception::SegmentationEvaluation& e = run.evaluation;
  std::vector<ObjectExtent> extents;
  for (const sim::SceneObject& o : scene.objects) extents.push_back(ExtentOf(o));
  const std::vector<StackPair> stacks = FindStacks(scene, extents);
  std::map<std::int32_t, int> index_of;  // scene id -> index into scene.objects
  for (std::size_t i = 0; i < scene.objects.size(); ++i) index_of[scene.objects[i].id.value()] = static_cast<int>(i);
  std::vector<std::map<std::int32_t, int>> composition(run.result.object_pixels.size());
  for (std::size_t s = 0; s < composition.size(); ++s)
    for (int px : run.result.object_pixels[s]) ++composition[s][run.frame.labels[px]];
  std::map<std::int32_t, int> dropped;
  for (const perception::DroppedSegment& d : run.result.dropped)
    for (int px : d.pixels) ++dropped[run.frame.labels[px]];
  const auto segment_text = [&](std::size_t s) {
    std::vector<std::pair<int, std::int32_t>> by_count;
    for (const auto& [label, c] : composition[s]) by_count.emplace_back(c, label);
    std::sort(by_count.rbegin(), by_count.rend());
    std::string text = "#" + std::to_string(s) + " [";
    for (std::size_t i = 0; i < by_count.size() && i < 3; ++i) {
      const std::int32_t l = by_count[i].second;
      text += (i ? ", " : "") + (l >= 0 ? "o" + std::to_string(l) : std::string(l == perception::kLabelTable ? "table" : "other")) + " " +
              std::to_string(by_count[i].first);
    }
    return text + "]";
  };
  const auto stack_text = [&](int i) {
    std::string text;
    for (const StackPair& p : stacks) {
      if (p.upper != i && p.lower != i) continue;
      char t[160];
      std::snprintf(t, sizeof t, "; %s o%d (rim visible %.1f mm, overhang %.1f mm, sides %.1f mm apart)%s", p.upper == i ? "on" : "under",
                    scene.objects[p.upper == i ? p.lower : p.upper].id.value(), 1e3 * p.ledge_m, 1e3 * p.overhang_m, 1e3 * p.side_offset_m,
                    p.flush ? " FLUSH" : "");
      text += t;
    }
    return text;
  };
  const auto in_flush = [&](int i) {
    for (const StackPair& p : stacks)
      if (p.flush && (p.upper == i || p.lower == i)) return true;
    return false;
  };
  bool header = false;
  const auto print_header = [&] {
    if (header) return;
    header = true;
    std::printf("scene %d: %zu objects, %d segments (scene generate --objects %zu --seed %llu; perceive --seed %llu)\n",
                index, scene.objects.size(), e.found_objects, scene.objects.size(),
                static_cast<unsigned long long>(scene_seed), static_cast<unsigned long long>(noise_seed));
  };
  for (const perception::ObjectMatch& m : e.objects) {
    if (!m.counted) continue;
    const auto it = index_of.find(m.true_id.value());
    if (it == index_of.end()) continue;
    const int i = it->second;
    const bool flush = in_flush(i);
    counts->objects_in_flush += flush;
    if (m.matched) {
      counts->matched_outside_flush += !flush;
      continue;
    }
    ++counts->unmatched;
    counts->unmatched_flush += flush;
    print_header();
    const sim::SceneObject& o = scene.objects[i];
    std::printf("  o%d %s, top %.0f mm%s: %d points, IoU %.2f, in %d segment(s) of its own\n", o.id.value(), Describe(o).c_str(),
                1e3 * (extents[i].top_m - scene.world.table.top_z_m), stack_text(i).c_str(), m.true_points, m.iou, m.segments);
    std::string where;
    int in_segments = 0;
    for (std::size_t s = 0; s < composition.size(); ++s) {
      const auto c = composition[s].find(o.id.value());
      if (c == composition[s].end()) continue;
      in_segments += c->second;
      if (c->second * 20 < m.true_points) continue;
      where += "    " + std::to_string(c->second) + " in " + segment_text(s) + "\n";
    }
    const int in_dropped = dropped.count(o.id.value()) ? dropped[o.id.value()] : 0;
    std::printf("%s    %d in dropped segments, %d in no segment\n", where.c_str(), in_dropped,
                m.true_points - in_segments - in_dropped);
  }
  for (std::size_t s = 0; s < e.segments.size(); ++s) {
    if (e.segments[s].objects_merged < 2) continue;
    print_header();
    std::printf("  merging segment %s\n", segment_text(s).c_str());
  }
}

struct StageSamples {
  std::vector<double> points, plane, hull, prism, supervoxels, lccp, objects, total, wall;
  void Add(const perception::StageTimes& t) {
    points.push_back(t.points_ms);
    plane.push_back(t.plane_ms);
    hull.push_back(t.hull_ms);
    prism.push_back(t.prism_ms);
    supervoxels.push_back(t.supervoxels_ms);
    lccp.push_back(t.lccp_ms);
    objects.push_back(t.objects_ms);
    total.push_back(t.total_ms);
    wall.push_back(t.wall_ms);
  }
};

void PrintTimes(const char* title, const StageSamples& s) {
  std::printf("\n%s (%zu frames), CPU time of the pipeline's thread [ms]\n", title, s.total.size());
  std::printf("  %-22s %8s %8s %8s %7s\n", "stage", "median", "p10", "p90", "share");
  const double total_mean = Summarize(s.total).mean;
  const auto row = [&](const char* name, const std::vector<double>& v) {
    const Summary m = Summarize(v);
    std::printf("  %-22s %8.2f %8.2f %8.2f %6.1f%%\n", name, m.median, m.p10, m.p90,
                total_mean > 0 ? 100.0 * m.mean / total_mean : 0.0);
  };
  row("depth -> points", s.points);
  row("RANSAC table plane", s.plane);
  row("table hull", s.hull);
  row("prism", s.prism);
  row("VCCS supervoxels", s.supervoxels);
  row("LCCP (+ fragments)", s.lccp);
  row("object geometry", s.objects);
  row("total", s.total);
  const Summary w = Summarize(s.wall);
  std::printf("  %-22s %8.2f %8.2f %8.2f   (wall clock on this machine, shared with other work)\n", "total, wall clock", w.median, w.p10, w.p90);
}

// What the benchmark counts over its scenes.
struct PerceptionTally {
  int true_objects = 0, matched = 0, found = 0, over = 0, extra = 0, under = 0, unmatched = 0, exact = 0, not_ok = 0,
      incomplete = 0;
  double iou_sum = 0;
  StageSamples all, most;  // most: the scenes with the most objects
  std::vector<double> render;
  std::vector<double> length_err, width_err, abs_size_err, yaw_err, center_err;  // [mm], [deg]
  std::vector<double> closing_err[kZones + 1];                                   // per zone, and all [mm]

  // Adds one scene's run; `most_objects` is the top of the --objects range.
  void Add(const sim::Scene& scene, const PerceptionRun& run, int most_objects) {
    const auto& e = run.evaluation;
    if (run.result.status != perception::PerceptionStatus::kOk) ++not_ok;
    true_objects += e.true_objects;
    matched += e.matched_objects;
    found += e.found_objects;
    over += e.over_segmented_objects;
    extra += e.extra_segments;
    under += e.under_segmented_segments;
    unmatched += e.unmatched_segments;
    exact += e.found_objects == e.true_objects && e.matched_objects == e.true_objects;
    iou_sum += e.mean_iou * e.true_objects;
    all.Add(run.result.times);
    if (static_cast<int>(scene.objects.size()) == most_objects) most.Add(run.result.times);
    render.push_back(run.render_ms);
  }

  // Adds the footprint errors of one scene's matched objects.
  void AddFootprints(const sim::Scene& scene, const PerceptionRun& run, const planning::ObjectGeometryConfig& geometry) {
    for (const perception::FootprintError& f : run.footprints) {
      length_err.push_back(1e3 * f.length_error_m);
      width_err.push_back(1e3 * f.width_error_m);
      abs_size_err.push_back(1e3 * std::abs(f.length_error_m));
      abs_size_err.push_back(1e3 * std::abs(f.width_error_m));
      if (f.yaw_defined) yaw_err.push_back(f.yaw_error_rad * 180.0 / M_PI);
      center_err.push_back(1e3 * f.center_error_m);
      // The closing extent the grasp check sees against the true narrow side (objects standing on
      // the table or on others alike).
      const sim::SceneObject* truth = nullptr;
      for (const sim::SceneObject& o : scene.objects)
        if (o.id == f.true_id) truth = &o;
      if (!truth || f.segment < 0 || f.segment >= static_cast<int>(run.result.scene.objects.size())) continue;
      const planning::TableFrame table(run.result.scene.table);
      const planning::ObjectFrame frame = planning::ComputeObjectFrame(run.result.scene.objects[f.segment], table, geometry);
      const double err_mm = 1e3 * (frame.extents_m.minCoeff() - sim::NarrowHorizontalSideM(*truth));
      closing_err[ZoneOf(*truth)].push_back(err_mm);
      closing_err[kZones].push_back(err_mm);
    }
  }
};

// The accuracy table (with --failures, the flush-stack counts).
void PrintAccuracy(const PerceptionTally& t, int count, const FailureCounts* failure_counts) {
  std::printf("\naccuracy against the object-id image\n");
  std::printf("  %-40s %-18s %s\n", "measure", "value", "target");
  std::printf("  %-40s %5.1f%% (%d/%d)    >= 90%%\n", "objects matched with IoU >= 0.7",
              t.true_objects ? 100.0 * t.matched / t.true_objects : 0.0, t.matched, t.true_objects);
  std::printf("  %-40s %.3f\n", "mean IoU per object", t.true_objects ? t.iou_sum / t.true_objects : 0.0);
  std::printf("  %-40s %d found / %d true\n", "objects", t.found, t.true_objects);
  std::printf("  %-40s %d/%d\n", "scenes segmented exactly (all matched)", t.exact, count);
  std::printf("  %-40s %d objects (%d extra segments)\n", "over-segmentation", t.over, t.extra);
  std::printf("  %-40s %d segments\n", "under-segmentation (objects merged)", t.under);
  std::printf("  %-40s %d\n", "unmatched segments (table, background)", t.unmatched);
  std::printf("  %-40s %d\n", "frames with status other than ok", t.not_ok);
  std::printf("  %-40s %d\n", "scenes the generator left incomplete", t.incomplete);
  if (failure_counts) {
    const int others = t.true_objects - failure_counts->objects_in_flush;
    std::printf("  %-40s %d of %d (%d objects in flush stacks)\n", "unmatched objects in flush stacks",
                failure_counts->unmatched_flush, failure_counts->unmatched, failure_counts->objects_in_flush);
    std::printf("  %-40s %5.1f%% (%d/%d)\n", "matched, objects not in flush stacks",
                others ? 100.0 * failure_counts->matched_outside_flush / others : 0.0, failure_counts->matched_outside_flush,
                others);
  }
}

// The footprint errors and the grasp-width calibration.
void PrintFootprints(const PerceptionTally& t, const planning::ObjectGeometryConfig& geometry) {
  std::printf("\nfootprints of the matched objects (oriented box on the table) against the true boxes\n");
  std::printf("  %-40s %8s %8s %8s %8s   %s\n", "measure", "median", "p10", "p90", "count", "target");
  const auto error_row = [](const char* name, const std::vector<double>& v, const char* target) {
    if (v.empty()) return std::printf("  %-40s %8s\n", name, "-"), void();
    const Summary m = Summarize(v);
    std::printf("  %-40s %8.2f %8.2f %8.2f %8zu   %s\n", name, m.median, m.p10, m.p90, v.size(), target);
  };
  error_row("length error, estimated - true [mm]", t.length_err, "");
  error_row("width error, estimated - true [mm]", t.width_err, "");
  error_row("|size error|, both sides [mm]", t.abs_size_err, "median < 3 mm");
  error_row("yaw error, elongated footprints [deg]", t.yaw_err, "");
  error_row("centre error, horizontal [mm]", t.center_err, "");
  const GripperDimensions gripper = DefaultGripperDimensions();
  std::printf("\ngrasp-width calibration: closing extent measured by the grasp check - true narrow side [mm]\n");
  std::printf("  %-40s %8s %8s %8s %8s %8s\n", "where", "median", "p95", "p99", "max", "count");
  for (int z = 0; z <= kZones; ++z) {
    std::vector<double> v = t.closing_err[z];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    std::printf("  %-40s %8.2f %8.2f %8.2f %8.2f %8zu\n", z == kZones ? "all matched objects" : kZoneNames[z],
                SortedQuantile(v, 0.5), SortedQuantile(v, 0.95), SortedQuantile(v, 0.99), v.back(), v.size());
  }
  std::printf("  grasp check: graspable when the closing extent <= opening %.1f mm - grasp_width_margin_m %.1f mm = %.1f mm;\n"
              "  removable (ground truth): narrow side <= opening - fit clearance %.1f mm = %.1f mm\n",
              1e3 * gripper.opening_width_m, 1e3 * geometry.grasp_width_margin_m,
              1e3 * (gripper.opening_width_m - geometry.grasp_width_margin_m), 1e3 * gripper.grasp_fit_clearance_m,
              1e3 * (gripper.opening_width_m - gripper.grasp_fit_clearance_m));
}

int RunBenchPerception(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"count"}, {"objects"}, {"seed"}, {"config"}, {"kinect"}, {"no-noise", false}, {"failures", false}, {"object-set"}},
            "bench perception");
  const sim::ObjectSet object_set = sim::ObjectSetFromString(args.Str("object-set", "default"), "bench perception --object-set");
  args.RequirePositional(0, "no positional arguments");
  const int count = static_cast<int>(args.IntInRange("count", 50, 1, 100000));
  const auto [lo, hi] = args.Range("objects", {3, 10});
  if (lo < 1 || hi < lo || hi > 40) throw BadInput("bench perception: --objects must be A..B with 1 <= A <= B <= 40");
  const std::uint64_t seed = args.Seed("seed", 0);
  const perception::SegmentationConfig config =
      args.Has("config") ? LoadConfigFile<perception::SegmentationConfig>(args.Str("config", "")) : perception::SegmentationConfig{};
  sim::KinectConfig kinect;
  if (args.Has("kinect")) {
    const std::string path = args.Str("kinect", "");
    kinect = LoadConfigFile<sim::KinectConfig>(path);
  }
  if (args.Has("no-noise")) kinect.noise.enabled = false;
  const bool list_failures = args.Has("failures");
  FailureCounts failure_counts;

  Rng rng(seed);
  PerceptionTally tally;
  const planning::ObjectGeometryConfig geometry;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    const int n = static_cast<int>(rng.UniformInt(lo, hi));
    const std::uint64_t scene_seed = rng.NextSeed();
    const std::uint64_t noise_seed = rng.NextSeed();
    const sim::GeneratorResult generated = GenerateBenchScene(n, scene_seed, object_set);
    tally.incomplete += !generated.complete;
    const sim::Scene& scene = generated.scene;
    const PerceptionRun run = RunPerception(scene, noise_seed, kinect, config);
    tally.Add(scene, run, static_cast<int>(hi));
    if (list_failures) PrintFailures(i, scene_seed, noise_seed, scene, run, &failure_counts);
    tally.AddFootprints(scene, run, geometry);
    PrintProgress("bench perception", i + 1, count,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }

  std::printf("perception benchmark: %d scenes of %lld..%lld objects, seed %llu, noise %s\n", count,
              static_cast<long long>(lo), static_cast<long long>(hi), static_cast<unsigned long long>(seed),
              kinect.noise.enabled ? "on" : "off");
  PrintAccuracy(tally, count, list_failures ? &failure_counts : nullptr);
  PrintFootprints(tally, geometry);
  PrintTimes("time per frame, all scenes", tally.all);
  if (!tally.most.total.empty()) {
    const std::string title = "time per frame, " + std::to_string(hi) + "-object scenes (target: total <= 100 ms)";
    PrintTimes(title.c_str(), tally.most);
  }
  const Summary r = Summarize(tally.render);
  std::printf("\n(world build + render + noise, not part of the pipeline: median %.1f ms)\n", r.median);
  return static_cast<int>(ExitCode::kOk);
}

const bool kRegistered = RegisterBench(
    {"perception", "segmentation accuracy vs ground truth and per-stage times", kHelp, &RunBenchPerception});

}  // namespace
}  // namespace declutter::tools
