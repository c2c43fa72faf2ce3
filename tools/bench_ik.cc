// `declutter bench ik`: the TRAC-IK protocol on the WAM (Beeson & Ames 2015): random joint vectors
// within the limits -> FK -> IK from the mid-range seed, with a tolerance and a time-out per pose.

#include <chrono>
#include <cstdio>

#include "common/error.h"
#include "common/rng.h"
#include "common/stats.h"
#include "control/ik.h"
#include "control/kinematics.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench ik [--samples N] [--seed S] [--timeout-ms T] [--tolerance E]\n\n"
    "The TRAC-IK protocol on the WAM + gripper TCP (models/wam.urdf, models/gripper.json): N joint\n"
    "vectors drawn uniformly within the joint limits (URDF limits less the safety margin), their TCP\n"
    "pose by forward kinematics, then IK from the mid-range seed with tolerance E (metres and radians)\n"
    "and a wall-clock budget of T ms per pose (damped least squares with seeded random restarts).\n"
    "Prints the solve rate and the mean, median, p10 and p90 solve time, the targets (solve rate\n"
    ">= 99.5%, mean <= 1 ms) and Orocos KDL's figures measured on this machine for reference.\n\n"
    "options:\n"
    "  --samples N      number of random poses (default 10000)\n"
    "  --seed S         seed of the joint-vector generator (default 1)\n"
    "  --timeout-ms T   time-out per pose in milliseconds (default 5)\n"
    "  --tolerance E    position [m] and orientation [rad] tolerance (default 1e-5)\n\n"
    "example:\n"
    "  declutter bench ik --samples 10000\n";

int RunBenchIk(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"samples"}, {"seed"}, {"timeout-ms"}, {"tolerance"}}, "bench ik");
  args.RequirePositional(0, "no positional arguments");
  const auto samples = static_cast<int>(args.IntInRange("samples", 10000, 1, 10000000));
  const std::uint64_t seed = args.Seed("seed", 1);
  const double timeout_ms = args.Double("timeout-ms", 5.0);
  const double tol = args.Double("tolerance", 1e-5);
  if (!(timeout_ms > 0)) throw BadInput("bench ik: --timeout-ms must be > 0");
  if (!(tol > 0)) throw BadInput("bench ik: --tolerance must be > 0");

  const control::Kinematics kin;
  control::IkConfig cfg;
  cfg.position_tolerance_m = tol;
  cfg.orientation_tolerance_rad = tol;
  cfg.timeout_s = timeout_ms * 1e-3;
  cfg.max_attempts = 1000000;
  const control::JointLimits& lim = kin.limits();
  const control::JointVector seed_q = lim.Middle();

  Rng rng(seed);
  std::vector<double> times_ms, solved_times_ms, attempts;
  int solved = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < samples; ++s) {
    control::JointVector q;
    for (int i = 0; i < control::kNumJoints; ++i) q[i] = rng.Uniform(lim.lower_rad[i], lim.upper_rad[i]);
    const Eigen::Isometry3d X = kin.Tcp(q);
    cfg.restart_seed = rng.NextSeed();
    const auto a = std::chrono::steady_clock::now();
    const control::IkResult r = control::SolveIk(kin, X, seed_q, cfg);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
    times_ms.push_back(ms);
    attempts.push_back(r.attempts);
    if (r.solved()) {
      ++solved;
      solved_times_ms.push_back(ms);
    }
    if ((s + 1) % 1000 == 0 || s + 1 == samples) {
      PrintProgress("bench ik", s + 1, samples,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  const Summary all = Summarize(times_ms);
  const Summary ok = Summarize(solved_times_ms);
  const Summary att = Summarize(attempts);
  std::printf("\nIK on the WAM + gripper TCP: %d random poses (seed %llu), tolerance %g, time-out %g ms, mid-range seed\n\n",
              samples, static_cast<unsigned long long>(seed), tol, timeout_ms);
  std::printf("| solver | solve rate | mean [ms] | median [ms] | p10 [ms] | p90 [ms] | max [ms] |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::printf("| declutter DLS + restarts (all poses) | %.2f%% | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
              100.0 * solved / samples, all.mean, all.median, all.p10, all.p90, all.max);
  std::printf("| declutter DLS + restarts (solved poses) | | %.3f | %.3f | %.3f | %.3f | %.3f |\n", ok.mean, ok.median,
              ok.p10, ok.p90, ok.max);
  std::printf("| target | >= 99.5%% | <= 1.0 | | | | |\n");
  std::printf("| reference: KDL ChainIkSolverPos_NR_JL (docs/facts/mujoco.md) | 58.1%% | 0.53 | | | | |\n");
  std::printf("| reference: KDL NR_JL + random restarts, 5 ms (docs/facts/mujoco.md) | 88.7%% | 1.38 | | | | |\n");
  std::printf("\nattempts per pose: mean %.2f, median %.0f, p90 %.0f, max %.0f\n", att.mean, att.median, att.p90, att.max);
  return 0;
}

const bool kRegistered = RegisterBench({"ik", "IK solve rate and time (TRAC-IK protocol)", kHelp, &RunBenchIk});

}  // namespace
}  // namespace declutter::tools
