// `declutter bench predicates`: time to compute the full symbolic state (frame geometry, on,
// block_grasp, push lengths and costs, block_dir) for 1, 5, 10 and 20 objects.

#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/gripper_dimensions.h"
#include "common/rng.h"
#include "common/stats.h"
#include "planning/symbolic_state.h"
#include "sim/ground_truth.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench predicates [--seed N] [--scenes N] [--repeats N]\n"
    "\n"
    "Times planning::ComputeSymbolicState on random ground-truth scenes (boxes and cylinders, 3-8 cm,\n"
    "standing apart on a 0.5 x 0.6 m patch of the table, so that neighbours block each other) with\n"
    "1, 5, 10 and 20 objects, on one core. Prints per object count the median, p10, p90 and max time,\n"
    "the FCL queries, box rejects and hulls per state, and the facts. Target: median <= 20 ms at 10.\n"
    "\n"
    "options:\n"
    "  --seed N      seed of the scene generator (default 1)\n"
    "  --scenes N    scenes per object count (default 5)\n"
    "  --repeats N   timed runs per scene (default 5)\n";

sim::Scene RandomScene(int n, Rng* rng) {
  sim::Scene s;
  s.world = WorldSpec();
  std::vector<std::pair<Eigen::Vector2d, double>> placed;  // centre, bounding radius
  for (int id = 0; id < n; ++id) {
    sim::SceneObject o;
    o.id = ObjectId(id);
    const bool box = rng->Bernoulli(0.7);
    double radius = 0;
    if (box) {
      o.shape = sim::ShapeType::kBox;
      o.size_m = Eigen::Vector3d(rng->Uniform(0.03, 0.08), rng->Uniform(0.03, 0.08), rng->Uniform(0.03, 0.10));
      o.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(rng->Uniform(0, M_PI), Eigen::Vector3d::UnitZ()));
      radius = 0.5 * std::hypot(o.size_m.x(), o.size_m.y());
      o.position_m.z() = 0.5 * o.size_m.z();
    } else {
      o.shape = sim::ShapeType::kCylinder;
      o.radius_m = rng->Uniform(0.015, 0.04);
      o.height_m = rng->Uniform(0.04, 0.12);
      radius = o.radius_m;
      o.position_m.z() = 0.5 * o.height_m;
    }
    for (int attempt = 0; attempt < 2000; ++attempt) {
      const Eigen::Vector2d c(rng->Uniform(0.40, 0.90), rng->Uniform(-0.30, 0.30));
      bool free = true;
      for (const auto& [pc, pr] : placed) free = free && (pc - c).norm() > pr + radius + 0.005;
      if (free) {
        o.position_m.x() = c.x(), o.position_m.y() = c.y();
        placed.emplace_back(c, radius);
        s.objects.push_back(o);
        break;
      }
    }
  }
  return s;
}

int RunBenchPredicates(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"seed", true}, {"scenes", true}, {"repeats", true}}, "bench predicates");
  args.RequirePositional(0, "no positional arguments");
  const std::uint64_t seed = args.Seed("seed", 1);
  const int scenes = static_cast<int>(args.IntInRange("scenes", 5, 1, 1000));
  const int repeats = static_cast<int>(args.IntInRange("repeats", 5, 1, 1000));
  const planning::GripperModel gripper(DefaultGripperDimensions());
  const planning::PredicateConfig config;
  Rng rng(seed);
  std::printf("bench predicates: ComputeSymbolicState on ground-truth scenes (seed %llu, %d scenes x %d runs)\n",
              static_cast<unsigned long long>(seed), scenes, repeats);
  std::printf("%8s %10s %10s %10s %10s %12s %12s %10s %8s %8s\n", "objects", "median_ms", "p10_ms", "p90_ms", "max_ms",
              "fcl_queries", "box_rejects", "hulls", "facts", "target");
  for (const int n : {1, 5, 10, 20}) {
    std::vector<double> ms, queries, rejects, hulls, facts;
    int placed_min = n;
    for (int s = 0; s < scenes; ++s) {
      const sim::Scene scene = RandomScene(n, &rng);
      placed_min = std::min<int>(placed_min, static_cast<int>(scene.objects.size()));
      const perception::TabletopScene tabletop = sim::GroundTruthTabletopScene(scene);
      for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const planning::SymbolicState st = planning::ComputeSymbolicState(tabletop, gripper, config);
        const auto t1 = std::chrono::steady_clock::now();
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        if (r == 0) {
          queries.push_back(static_cast<double>(st.stats.fcl_queries));
          rejects.push_back(static_cast<double>(st.stats.box_rejects));
          hulls.push_back(static_cast<double>(st.stats.hulls_built));
          facts.push_back(static_cast<double>(st.facts.size()));
        }
      }
    }
    const Summary t = Summarize(ms);
    std::printf("%8d %10.2f %10.2f %10.2f %10.2f %12.0f %12.0f %10.0f %8.0f %8s%s\n", n, t.median, t.p10, t.p90, t.max,
                Summarize(queries).median, Summarize(rejects).median, Summarize(hulls).median, Summarize(facts).median,
                n == 10 ? (t.median <= 20.0 ? "<=20 ok" : "<=20 MISS") : "-",
                placed_min < n ? "  (fewer objects placed)" : "");
  }
  std::printf("(counts are medians per state; times on one core of this machine)\n");
  return 0;
}

const bool kRegistered = RegisterBench({"predicates", "symbolic state time for 1, 5, 10, 20 objects (target 20 ms at 10)",
                                        kHelp, &RunBenchPredicates});

}  // namespace
}  // namespace declutter::tools
