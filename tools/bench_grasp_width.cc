// `declutter bench grasp-width`: what the simulated fingers physically tolerate. Boxes whose narrow
// side approaches the gripper's opening, alone at the table's near and far edge, each cleared by a
// whole episode (synthetic Kinect with noise -> segmentation -> predicates -> plan -> grasp at the
// perceived pose in MuJoCo) with the grasp check's width margin switched off, so that every box is
// tried: does it end in the bin? With `bench perception`'s closing-extent table this calibrates the
// grasp check's margin and the fingers' fit clearance (models/gripper.json).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/rng.h"
#include "common/stats.h"
#include "common/world_spec.h"
#include "control/executor.h"
#include "control/kinematics.h"
#include "sim/kinect.h"
#include "sim/scene_geometry.h"
#include "sim/scene_io.h"
#include "sim/sim_backend.h"
#include "sim/sim_ground_truth.h"
#include "sim/world.h"
#include "tools/cli.h"
#include "tools/episode_seed.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench grasp-width [--trials N] [--seed S] [--widths W1,W2,...]\n\n"
    "Physical grasp trials of boxes near the gripper's opening: for each narrow side W (default\n"
    "0.060, 0.065, 0.068, 0.069, 0.070 m) and each of the table's near edge (x = 0.40 m) and far edge\n"
    "(x = 0.78 m), N boxes (long side 10 cm, 6 cm tall, random yaw and y offset) are each cleared by a\n"
    "whole episode: the synthetic Kinect with noise, segmentation, predicates, planning and a grasp at\n"
    "the perceived pose in MuJoCo. The grasp check's width margin is switched off (every box is\n"
    "tried), so the table says what the fingers hold at the pose perception gives them, and what the\n"
    "grasp check measured across them (closing extent - true width). A box counts as held when it\n"
    "ends in the bin.\n\n"
    "options:\n"
    "  --trials N        boxes per width and edge (default 6)\n"
    "  --seed S          base seed (default 0): trial i of a cell uses a seed drawn from it\n"
    "  --widths LIST     comma-separated narrow sides in metres\n\n"
    "example:\n"
    "  declutter bench grasp-width --trials 6\n";

struct Trial {
  bool removed = false;
  bool attempted = false;   // a grasp was executed
  double closing_error_mm = NAN;
  std::string outcome;
};

Trial RunTrial(double width_m, double x_m, std::uint64_t seed) {
  Rng rng(seed);
  sim::Scene scene;
  scene.name = "grasp_width";
  scene.world = DefaultWorldSpec();
  sim::SceneObject box;
  box.id = ObjectId(0);
  box.size_m = Eigen::Vector3d(0.10, width_m, 0.06);
  box.position_m = Eigen::Vector3d(x_m, rng.Uniform(-0.15, 0.15), 0.03);
  box.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(-M_PI, M_PI), Eigen::Vector3d::UnitZ()));
  box.mass_kg = 0.15;
  box.friction = 0.8;
  scene.objects = {box};
  sim::SimWorld world(scene);
  sim::SyntheticKinect kinect(world.model(), sim::KinectConfig{}, EpisodeKinectSeed(seed));
  sim::SimBackend backend(&world, {}, [&](sim::SimWorld& w) { return kinect.Capture(w.data()); });
  sim::SimGroundTruth truth(&world);
  const control::Kinematics kinematics;
  control::ExecutorConfig config;
  config.predicates.geometry.grasp_width_margin_m = -0.05;  // try every box
  config.max_actions = 2;
  control::Executor executor(&backend, &truth, &kinematics, scene.world, config);
  control::EpisodeRecord record;
  executor.Run(&record);
  Trial t;
  t.outcome = record.outcome;
  t.removed = record.metrics.value("removed", 0) == 1;
  t.attempted = record.metrics.value("grasps", 0) > 0;
  if (!record.steps.empty() && record.steps[0].contains("geometry") && !record.steps[0]["geometry"].empty()) {
    const auto& e = record.steps[0]["geometry"][0]["extents_m"];
    t.closing_error_mm = 1e3 * (std::min(e[0].get<double>(), e[1].get<double>()) - width_m);
  }
  return t;
}

int RunBenchGraspWidth(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"trials"}, {"seed"}, {"widths"}}, "bench grasp-width");
  args.RequirePositional(0, "no positional arguments");
  const int trials = static_cast<int>(args.IntInRange("trials", 6, 1, 1000));
  const std::uint64_t seed = args.Seed("seed", 0);
  std::vector<double> widths = {0.060, 0.065, 0.068, 0.069, 0.070};
  if (args.Has("widths")) {
    widths.clear();
    const std::string list = args.Str("widths", "");
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t comma = list.find(',', start);
      const std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      char* end = nullptr;
      const double w = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !(w > 0.01 && w < 0.2))
        throw BadInput("bench grasp-width: --widths expects metres in (0.01, 0.2), comma-separated; bad item '" + item + "'");
      widths.push_back(w);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  const GripperDimensions gripper = DefaultGripperDimensions();
  const struct { const char* name; double x_m; } edges[] = {{"near edge (x 0.40 m)", 0.40}, {"far edge (x 0.78 m)", 0.78}};
  std::printf("declutter bench grasp-width: %d trials per cell, seed %llu, opening %.1f mm\n\n", trials,
              static_cast<unsigned long long>(seed), 1e3 * gripper.opening_width_m);
  std::printf("| narrow side | clearance | where | held | grasped | closing extent - true [mm]: median, max |\n|---|---|---|---|---|---|\n");
  Rng master(seed);
  const auto t0 = std::chrono::steady_clock::now();
  const int total = static_cast<int>(widths.size()) * 2 * trials;
  int done = 0;
  for (double w : widths) {
    for (const auto& edge : edges) {
      int held = 0, grasped = 0;
      std::vector<double> err;
      std::map<std::string, int> outcomes;
      for (int i = 0; i < trials; ++i) {
        const Trial t = RunTrial(w, edge.x_m, master.NextSeed());
        held += t.removed;
        grasped += t.attempted;
        if (std::isfinite(t.closing_error_mm)) err.push_back(t.closing_error_mm);
        PrintProgress("bench grasp-width", ++done, total,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      const Summary e = Summarize(err);
      std::printf("| %.1f mm | %.1f mm | %s | %d/%d | %d | %.1f, %.1f |\n", 1e3 * w, 1e3 * (gripper.opening_width_m - w),
                  edge.name, held, trials, grasped, e.median, e.max);
      std::fflush(stdout);
    }
  }
  return static_cast<int>(ExitCode::kOk);
}

const bool kRegistered = RegisterBench({"grasp-width", "physical grasps of boxes near the gripper's opening", kHelp,
                                        &RunBenchGraspWidth});

}  // namespace
}  // namespace declutter::tools
