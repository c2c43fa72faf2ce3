// `declutter bench motion`: time to build grasp and push motions (IK included), the simulator's
// real-time factor while executing them, and the success rates of issue 7's simulated trials.

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/stats.h"
#include "control/kinematics.h"
#include "control/motion.h"
#include "tools/cli.h"
#include "tools/motion_trials.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench motion [--trials N] [--seed S] [--only grasp|push|all] [--verbose]\n\n"
    "Simulated trials of issue 7, each an isolated object at a seeded random reachable pose on the\n"
    "table (0.40-0.70 m from the J1 axis), the arm starting at home:\n"
    "  grasp: a 5x5x5 cm box, a lying 6x15x6 cm box and a cylinder (r 2.5 cm, h 10 cm), N trials each,\n"
    "         top-down grasp -> lift -> bin; success = the object ends inside the bin (target >= 95%);\n"
    "  push:  a 5x5x5 cm box pushed 10 cm along each of its 4 body directions, N trials per direction;\n"
    "         success = displacement within 2 cm of the commanded one and yaw change < 15 deg\n"
    "         (target >= 90%); the TCP tracking error during the push is reported (target < 1 cm).\n"
    "Prints the time to build each motion (IK included) and the real-time factor of the execution\n"
    "(simulated seconds per wall second), with median and spread.\n\n"
    "options:\n"
    "  --trials N     trials per shape / per push direction (default 40)\n"
    "  --seed S       base seed; trial i uses S + i (default 1)\n"
    "  --only WHAT    grasp, push or all (default all)\n"
    "  --verbose      print every failed trial's reason\n\n"
    "example:\n"
    "  declutter bench motion --trials 40\n";

void PrintRow(const char* name, const std::vector<double>& v, const char* unit, const char* target) {
  const Summary s = Summarize(v);
  std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %s | %s |\n", name, s.count, s.median, s.mean, s.p10, s.p90,
              s.max, unit, target);
}

int RunBenchMotion(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"trials"}, {"seed"}, {"only"}, {"verbose", false}}, "bench motion");
  args.RequirePositional(0, "no positional arguments");
  const int trials = static_cast<int>(args.IntInRange("trials", 40, 1, 10000));
  const std::uint64_t seed = args.Seed("seed", 1);
  const std::string only = args.Choice("only", "all", {"grasp", "push", "all"});
  const bool verbose = args.Has("verbose");
  const control::Kinematics kin;

  std::vector<double> grasp_plan_ms, push_plan_ms, rtf, push_tcp_err_mm;
  std::printf("declutter bench motion: %d trials per case, seed %llu\n\n", trials, static_cast<unsigned long long>(seed));
  std::printf("| case | trials | planned | executed | success | rate | target |\n|---|---|---|---|---|---|---|\n");
  const auto t0 = std::chrono::steady_clock::now();
  const int total = (only != "push" ? 3 * trials : 0) + (only != "grasp" ? 4 * trials : 0);
  int done = 0;
  std::vector<std::string> failures;
  if (only != "push") {
    for (TrialShape shape : {TrialShape::kCube, TrialShape::kLyingBox, TrialShape::kCylinder}) {
      int planned = 0, executed = 0, ok = 0;
      for (int i = 0; i < trials; ++i) {
        const TrialOutcome o = RunGraspTrial(shape, seed + i, kin);
        planned += o.planned;
        executed += o.executed;
        ok += o.success;
        if (o.planned) grasp_plan_ms.push_back(o.plan_ms);
        if (o.wall_s > 0) rtf.push_back(o.simulated_s / o.wall_s);
        if (!o.success) {
          failures.push_back(std::string("grasp ") + ToString(shape) + " seed " + std::to_string(seed + i) + ": " +
                             (!o.planned ? o.plan_failure : !o.executed ? o.execution_failure : "object not in the bin"));
        }
        PrintProgress("bench motion", ++done, total,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::printf("| grasp %s | %d | %d | %d | %d | %.1f%% | >= 95%% |\n", ToString(shape), trials, planned, executed, ok,
                  100.0 * ok / trials);
      std::fflush(stdout);
    }
  }
  if (only != "grasp") {
    const char* dirs[4] = {"+x", "-x", "+y", "-y"};
    for (int k = 0; k < 4; ++k) {
      int planned = 0, executed = 0, ok = 0;
      for (int i = 0; i < trials; ++i) {
        const TrialOutcome o = RunPushTrial(k, seed + 1000 + i, kin);
        planned += o.planned;
        executed += o.executed;
        ok += o.success;
        if (o.planned) push_plan_ms.push_back(o.plan_ms);
        if (o.wall_s > 0) rtf.push_back(o.simulated_s / o.wall_s);
        if (o.executed) push_tcp_err_mm.push_back(1000 * o.max_tcp_error_m);
        if (!o.success) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "displacement error %.1f mm, yaw change %.1f deg", 1000 * o.displacement_error_m,
                        o.yaw_change_rad * 180 / M_PI);
          failures.push_back(std::string("push ") + dirs[k] + " seed " + std::to_string(seed + 1000 + i) + ": " +
                             (!o.planned ? o.plan_failure : !o.executed ? o.execution_failure : buf));
        }
        PrintProgress("bench motion", ++done, total,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::printf("| push 5 cm box 10 cm along %s | %d | %d | %d | %d | %.1f%% | >= 90%% |\n", dirs[k], trials, planned,
                  executed, ok, 100.0 * ok / trials);
      std::fflush(stdout);
    }
  }
  std::printf("\n| measure | n | median | mean | p10 | p90 | max | unit | target |\n|---|---|---|---|---|---|---|---|---|\n");
  if (!grasp_plan_ms.empty()) PrintRow("build grasp motion", grasp_plan_ms, "ms", "-");
  if (!push_plan_ms.empty()) PrintRow("build push motion", push_plan_ms, "ms", "-");
  if (!push_tcp_err_mm.empty()) PrintRow("TCP tracking error during push", push_tcp_err_mm, "mm", "< 10");
  if (!rtf.empty()) PrintRow("real-time factor while executing", rtf, "sim s / wall s", "-");
  if (verbose) {
    std::printf("\nfailed trials:\n");
    for (const std::string& f : failures) std::printf("  %s\n", f.c_str());
  }
  return 0;
}

const bool kRegistered =
    RegisterBench({"motion", "grasp/push motion build time, sim real-time factor, trial success", kHelp, &RunBenchMotion});

}  // namespace
}  // namespace declutter::tools
