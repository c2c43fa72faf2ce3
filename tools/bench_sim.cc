// `declutter bench sim`: physics steps per second of the full world under the arm controller, next to a
// bare mj_step loop on the same compiled model in the same run.

#include <mujoco/mujoco.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "common/stats.h"
#include "common/world_spec.h"
#include "sim/scene_generator.h"
#include "sim/world.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench sim [--objects N] [--seed S] [--steps K] [--trials T]\n\n"
    "Steps per second of the full MuJoCo world: the WAM with its gripper, table, bin and N settled\n"
    "clutter objects (generated with the seed), 2 ms time step, the arm holding its home pose under\n"
    "the PD + gravity-compensation controller. Three loops run on the same compiled model in the\n"
    "same process, interleaved, each trial from the same saved state:\n"
    "  bare      MuJoCo alone: mj_step1, copy the torques our controller computed in a first run,\n"
    "            mj_step2 (MuJoCo's split of mj_step), so it simulates bit for bit the same motion\n"
    "  Step(K)   SimWorld::Step(K): controller every step, one kinematics update at the end\n"
    "  Step(1)   K calls of SimWorld::Step(1) (a caller that acts every 2 ms)\n"
    "Prints median, p10 and p90 of steps/s over the trials and the overhead of our loops over bare\n"
    "MuJoCo. Targets (issue 2): overhead <= 5 %, >= 10,000 steps/s on one core.\n\n"
    "options:\n"
    "  --objects N   clutter objects (default 10)\n"
    "  --seed S      generator seed (default 1)\n"
    "  --steps K     physics steps per trial (default 2000 = 4 s simulated; the replayed open-loop arm\n"
    "                drifts from our run by ~1e-10 rad after 2000 steps, growing tenfold every 0.5 s)\n"
    "  --trials T    trials per loop (default 15)\n\n"
    "example:\n"
    "  declutter bench sim\n";

/// CPU time of this thread [s]: on a shared machine, time spent descheduled does not count.
double ThreadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/// Runs `f` (which makes `steps` physics steps); appends steps per CPU second and per wall second.
template <typename F>
void Time(int steps, std::vector<double>* cpu_rate, std::vector<double>* wall_rate, F&& f) {
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = ThreadCpuS();
  f();
  cpu_rate->push_back(steps / (ThreadCpuS() - c0));
  wall_rate->push_back(steps / std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
}

// The controller's torques over `steps` steps from `start`, and how far the bare loop replaying them
// ends from the controller's own run (arm joints [rad], object positions [m]).
struct Replay {
  std::vector<double> torques;  // steps x nu
  double arm_diff = 0.0, object_diff = 0.0;
};

// The bare loop replays the controller's torques, step by step, so that it simulates exactly the
// same motion: the held arm is an unstable equilibrium open loop, so constant torques (or even
// mj_step, which differs from mj_step1 + mj_step2 in the last bit) would let it fall and change
// the workload. mj_step1 + mj_step2 is MuJoCo's own split of mj_step (same stages, same cost).
Replay RecordReplay(const mjData* start, int steps, sim::SimWorld* world) {
  const mjModel* m = world->model();
  mjData* d = world->data();
  Replay r;
  std::vector<double>& replay = r.torques;
  replay.resize(static_cast<std::size_t>(steps) * m->nu);
  mj_copyData(d, m, start);
  for (int k = 0; k < steps; ++k) {
    world->Step(1);
    std::memcpy(replay.data() + static_cast<std::size_t>(k) * m->nu, d->ctrl, sizeof(double) * m->nu);
  }
  const Eigen::VectorXd arm_ours = world->ArmPositions();
  std::vector<Eigen::Vector3d> p_ours;
  for (int k = 0; k < world->num_objects(); ++k) p_ours.push_back(world->ObjectPose(k).translation());
  mj_copyData(d, m, start);
  for (int k = 0; k < steps; ++k) {
    mj_step1(m, d);
    std::memcpy(d->ctrl, replay.data() + static_cast<std::size_t>(k) * m->nu, sizeof(double) * m->nu);
    mj_step2(m, d);
  }
  r.arm_diff = (world->ArmPositions() - arm_ours).cwiseAbs().maxCoeff();
  for (int k = 0; k < world->num_objects(); ++k) r.object_diff = std::max(r.object_diff, (world->ObjectPose(k).translation() - p_ours[k]).norm());
  return r;
}

int RunBenchSim(const std::vector<std::string>& tokens) {
  const Args args(tokens, {{"objects"}, {"seed"}, {"steps"}, {"trials"}}, "bench sim");
  args.RequirePositional(0, "no positional arguments");
  sim::GeneratorConfig gen;
  gen.num_objects = static_cast<int>(args.IntInRange("objects", 10, 1, 20));
  const std::uint64_t seed = args.Seed("seed", 1);
  const int steps = static_cast<int>(args.IntInRange("steps", 2000, 100, 1000000));
  const int trials = static_cast<int>(args.IntInRange("trials", 15, 1, 100));

  const sim::GeneratorResult generated = sim::GenerateScene(gen, seed, DefaultWorldSpec());
  if (!generated.complete) {
    std::fprintf(stderr, "declutter bench sim: scene generation failed: %s\n", generated.message.c_str());
    return static_cast<int>(ExitCode::kTimeout);
  }
  sim::SimWorld world(generated.scene);
  world.Settle(1.0, 0.005);
  world.Step(50);  // the controller's torques are now in ctrl[0..6]
  const mjModel* m = world.model();
  mjData* d = world.data();
  // Every loop starts from a full copy of this state (mj_copyData: warm starts and all).
  sim::DataPtr start(mj_makeData(m));
  mj_copyData(start.get(), m, d);
  auto Restore = [&] { mj_copyData(d, m, start.get()); };
  std::printf("world: WAM + gripper + %d settled objects (seed %llu), %d contacts at rest, nq %d, nv %d, timestep %.3f s\n",
              world.num_objects(), static_cast<unsigned long long>(seed), d->ncon, m->nq, m->nv, m->opt.timestep);

  const Replay replay_run = RecordReplay(start.get(), steps, &world);
  const std::vector<double>& replay = replay_run.torques;
  const double arm_diff = replay_run.arm_diff, object_diff = replay_run.object_diff;

  std::vector<double> bare, ours, ours1, bare_wall, ours_wall, ours1_wall;
  double max_err = 0.0;
  for (int t = 0; t < trials; ++t) {
    // Rotate the order of the three loops from trial to trial, so none always runs first.
    for (int j = 0; j < 3; ++j) {
      Restore();
      switch ((t + j) % 3) {
        case 0:
          Time(steps, &bare, &bare_wall, [&] {
            const double* u = replay.data();
            for (int k = 0; k < steps; ++k, u += m->nu) {
              mj_step1(m, d);
              std::memcpy(d->ctrl, u, sizeof(double) * m->nu);
              mj_step2(m, d);
            }
          });
          break;
        case 1:
          Time(steps, &ours, &ours_wall, [&] { world.Step(steps); });
          max_err = std::max(max_err, (world.ArmPositions() - world.ArmTarget()).cwiseAbs().maxCoeff());
          break;
        default:
          Time(steps, &ours1, &ours1_wall, [&] {
            for (int k = 0; k < steps; ++k) world.Step(1);
          });
      }
    }
  }
  const Summary sb = Summarize(bare), so = Summarize(ours), s1 = Summarize(ours1);
  const std::string header = "loop (" + std::to_string(trials) + " trials x " + std::to_string(steps) + " steps)";
  std::printf("\nsteps per second of thread CPU time (one core):\n");
  std::printf("%-34s %12s %12s %12s %10s %14s\n", header.c_str(), "median [1/s]", "p10", "p90", "overhead", "wall median");
  auto row = [&](const char* name, const Summary& s, const std::vector<double>& wall) {
    std::printf("%-34s %12.0f %12.0f %12.0f %9.1f%% %14.0f\n", name, s.median, s.p10, s.p90, 100.0 * (sb.median / s.median - 1.0),
                Summarize(wall).median);
  };
  row("bare mj_step1+2 (replayed torques)", sb, bare_wall);
  row("SimWorld::Step(K), controller", so, ours_wall);
  row("SimWorld::Step(1) x K, controller", s1, ours1_wall);
  const double overhead = sb.median / so.median - 1.0;
  const double overhead1 = sb.median / s1.median - 1.0;
  std::printf("\ntarget: overhead <= 5.0%%  -> Step(K) %s (%.1f%%), Step(1) %s (%.1f%%)\n", overhead <= 0.05 ? "met" : "MISSED",
              100 * overhead, overhead1 <= 0.05 ? "met" : "MISSED", 100 * overhead1);
  std::printf("target: >= 10000 steps/s -> %s (%.0f steps/s under the controller)\n", so.median >= 10000 ? "met" : "MISSED",
              so.median);
  std::printf("bare replay vs our run after %d steps: arm joints differ by %.1e rad, object positions by %.1e m\n", steps,
              arm_diff, object_diff);
  std::printf("arm holds its pose: largest joint error %.2e rad; status %s\n", max_err,
              world.status() == sim::SimStatus::kOk ? "ok" : world.status_message().c_str());
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {  // timings on a shared machine need this context
    char buf[128] = "";
    if (std::fgets(buf, sizeof buf, f)) std::printf("load average during the run: %s", buf);
    std::fclose(f);
  }
  return 0;
}

const bool kRegistered = RegisterBench({"sim", "physics steps/s of the full world vs bare mj_step", kHelp, &RunBenchSim});

}  // namespace
}  // namespace declutter::tools
