// `declutter bench perception`: segmentation accuracy against ground truth and per-stage times over
// seeded random scenes.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/rng.h"
#include "common/world_spec.h"
#include "common/stats.h"
#include "perception/tabletop.h"
#include "sim/kinect.h"
#include "sim/scene_generator.h"
#include "tools/cli.h"
#include "tools/perception_run.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench perception [--count N] [--objects A..B] [--seed S] [--config FILE] [--kinect FILE] [--no-noise]\n"
    "\n"
    "Generates N seeded random scenes (sim scene generator) with A..B objects each, renders each one's\n"
    "synthetic Kinect frame (noise on), segments it and compares the segments with the object-id image.\n"
    "Prints the fraction of objects matched with IoU >= 0.7 (target >= 90%), over- and under-\n"
    "segmentation counts, the footprint errors of the matched objects (their oriented box on the table\n"
    "against the true box: length, width and yaw; target: median size error < 3 mm), and the time of\n"
    "every pipeline stage (median, p10-p90 spread, share of the total) over all scenes and over the\n"
    "scenes with the most objects (target: <= 100 ms per frame for a 10-object scene, all stages, one\n"
    "core).\n"
    "\n"
    "options:\n"
    "  --count N        number of scenes (default 50)\n"
    "  --objects A..B   objects per scene, drawn uniformly (default 3..10)\n"
    "  --seed S         master seed: scene seeds and noise seeds are drawn from it (default 0)\n"
    "  --config FILE    segmentation config JSON (default: built-in defaults)\n"
    "  --kinect FILE    synthetic Kinect config JSON, e.g. {\"noise\": {\"lateral_noise\": false}} (default:\n"
    "                   built-in defaults, noise on)\n"
    "  --no-noise       clean depth\n"
    "\n"
    "example:\n"
    "  declutter bench perception --count 50 --objects 3..10 --seed 0\n";

/// A settled random clutter scene of `n` objects (sim scene generator, default settings).
sim::GeneratorResult GenerateBenchScene(int n, std::uint64_t seed) {
  sim::GeneratorConfig config;
  config.num_objects = n;
  return sim::GenerateScene(config, seed, DefaultWorldSpec());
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

int RunBenchPerception(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"count"}, {"objects"}, {"seed"}, {"config"}, {"kinect"}, {"no-noise", false}}, "bench perception");
  args.RequirePositional(0, "no positional arguments");
  const int count = static_cast<int>(args.IntInRange("count", 50, 1, 100000));
  const auto [lo, hi] = args.Range("objects", {3, 10});
  if (lo < 1 || hi < lo || hi > 40) throw BadInput("bench perception: --objects must be A..B with 1 <= A <= B <= 40");
  const std::uint64_t seed = args.Seed("seed", 0);
  const perception::SegmentationConfig config =
      args.Has("config") ? perception::LoadSegmentationConfig(args.Str("config", "")) : perception::SegmentationConfig{};
  sim::KinectConfig kinect;
  if (args.Has("kinect")) {
    const std::string path = args.Str("kinect", "");
    kinect = sim::LoadKinectConfig(JsonReader(LoadJsonFile(path), path));
  }
  if (args.Has("no-noise")) kinect.noise.enabled = false;

  Rng rng(seed);
  int true_objects = 0, matched = 0, found = 0, over = 0, extra = 0, under = 0, unmatched = 0, exact = 0, not_ok = 0, incomplete = 0;
  double iou_sum = 0;
  StageSamples all, most;
  std::vector<double> render;
  std::vector<double> length_err, width_err, abs_size_err, yaw_err, center_err;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    const int n = static_cast<int>(rng.UniformInt(lo, hi));
    const std::uint64_t scene_seed = rng.NextSeed();
    const std::uint64_t noise_seed = rng.NextSeed();
    const sim::GeneratorResult generated = GenerateBenchScene(n, scene_seed);
    incomplete += !generated.complete;
    const sim::Scene& scene = generated.scene;
    const PerceptionRun run = RunPerception(scene, noise_seed, kinect, config);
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
    if (static_cast<int>(scene.objects.size()) == hi) most.Add(run.result.times);
    render.push_back(run.render_ms);
    for (const perception::FootprintError& f : run.footprints) {
      length_err.push_back(1e3 * f.length_error_m);
      width_err.push_back(1e3 * f.width_error_m);
      abs_size_err.push_back(1e3 * std::abs(f.length_error_m));
      abs_size_err.push_back(1e3 * std::abs(f.width_error_m));
      if (f.yaw_defined) yaw_err.push_back(f.yaw_error_rad * 180.0 / M_PI);
      center_err.push_back(1e3 * f.center_error_m);
    }
    PrintProgress("bench perception", i + 1, count,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }

  std::printf("perception benchmark: %d scenes of %lld..%lld objects, seed %llu, noise %s\n", count,
              static_cast<long long>(lo), static_cast<long long>(hi), static_cast<unsigned long long>(seed),
              kinect.noise.enabled ? "on" : "off");
  std::printf("\naccuracy against the object-id image\n");
  std::printf("  %-40s %-18s %s\n", "measure", "value", "target");
  std::printf("  %-40s %5.1f%% (%d/%d)    >= 90%%\n", "objects matched with IoU >= 0.7",
              true_objects ? 100.0 * matched / true_objects : 0.0, matched, true_objects);
  std::printf("  %-40s %.3f\n", "mean IoU per object", true_objects ? iou_sum / true_objects : 0.0);
  std::printf("  %-40s %d found / %d true\n", "objects", found, true_objects);
  std::printf("  %-40s %d/%d\n", "scenes segmented exactly (all matched)", exact, count);
  std::printf("  %-40s %d objects (%d extra segments)\n", "over-segmentation", over, extra);
  std::printf("  %-40s %d segments\n", "under-segmentation (objects merged)", under);
  std::printf("  %-40s %d\n", "unmatched segments (table, background)", unmatched);
  std::printf("  %-40s %d\n", "frames with status other than ok", not_ok);
  std::printf("  %-40s %d\n", "scenes the generator left incomplete", incomplete);
  std::printf("\nfootprints of the matched objects (oriented box on the table) against the true boxes\n");
  std::printf("  %-40s %8s %8s %8s %8s   %s\n", "measure", "median", "p10", "p90", "count", "target");
  const auto error_row = [](const char* name, const std::vector<double>& v, const char* target) {
    if (v.empty()) return std::printf("  %-40s %8s\n", name, "-"), void();
    const Summary m = Summarize(v);
    std::printf("  %-40s %8.2f %8.2f %8.2f %8zu   %s\n", name, m.median, m.p10, m.p90, v.size(), target);
  };
  error_row("length error, estimated - true [mm]", length_err, "");
  error_row("width error, estimated - true [mm]", width_err, "");
  error_row("|size error|, both sides [mm]", abs_size_err, "median < 3 mm");
  error_row("yaw error, elongated footprints [deg]", yaw_err, "");
  error_row("centre error, horizontal [mm]", center_err, "");
  PrintTimes("time per frame, all scenes", all);
  if (!most.total.empty()) {
    const std::string title = "time per frame, " + std::to_string(hi) + "-object scenes (target: total <= 100 ms)";
    PrintTimes(title.c_str(), most);
  }
  const Summary r = Summarize(render);
  std::printf("\n(world build + render + noise, not part of the pipeline: median %.1f ms)\n", r.median);
  return static_cast<int>(ExitCode::kOk);
}

const bool kRegistered = RegisterBench(
    {"perception", "segmentation accuracy vs ground truth and per-stage times", kHelp, &RunBenchPerception});

}  // namespace
}  // namespace declutter::tools
