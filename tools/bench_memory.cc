// `declutter bench memory`: resident memory over a long single-process run (issue 20): many
// episodes through the library in this one process, RSS sampled after every executed step.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/world_spec.h"
#include "control/executor.h"
#include "control/kinematics.h"
#include "sim/kinect.h"
#include "sim/scene_generator.h"
#include "sim/sim_backend.h"
#include "sim/sim_ground_truth.h"
#include "sim/world.h"
#include "tools/cli.h"
#include "tools/episode_seed.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench memory [--steps N] [--objects K] [--seed S] [--perception M] [--out FILE]\n\n"
    "Runs clearing episodes one after the other in this one process (random scenes of K objects,\n"
    "seeds S, S+1, ...; the same loop as `declutter run`, without writing episode folders) until N\n"
    "steps have been executed, and samples the resident set size (RSS, /proc/self/statm) after\n"
    "every step. Prints RSS at steps 1, 10, 50, 100, ..., N and the growth from step 50 to the end\n"
    "(per 100 steps): a long run must keep its memory bounded (target: under 16 MiB per 100 steps\n"
    "once warm). With --out, writes every sample as JSON lines (step, episode, rss_mib).\n\n"
    "options:\n"
    "  --steps N        executed steps (default 200; 10..100000)\n"
    "  --objects K      objects per scene (default 6; 1..20)\n"
    "  --seed S         first scene seed (default 0)\n"
    "  --perception M   depth (default: render and segment every frame) | ground-truth\n"
    "  --out FILE       the samples as JSON lines\n";

double RssMib() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

struct Sample {
  int step = 0;
  int episode = 0;
  double rss_mib = 0.0;
};

int Run(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"steps"}, {"objects"}, {"seed"}, {"perception"}, {"out"}}, "bench memory");
  args.RequirePositional(0, "no positional arguments");
  const int steps = static_cast<int>(args.IntInRange("steps", 200, 10, 100000));
  const int objects = static_cast<int>(args.IntInRange("objects", 6, 1, 20));
  const std::uint64_t seed0 = args.Seed("seed", 0);
  nlohmann::json config_json = nlohmann::json::object();
  config_json["perception"] = args.Choice("perception", "depth", {"depth", "ground-truth"});
  const control::ExecutorConfig config = ConfigFromJson<control::ExecutorConfig>(config_json, "options");
  const WorldSpec world_spec = DefaultWorldSpec();

  std::vector<Sample> samples;
  const double rss_start = RssMib();
  int episode = 0;
  // Every episode executes at least one action or ends; the episode bound keeps a run of
  // actionless episodes (all objects out of reach) finite.
  for (; static_cast<int>(samples.size()) < steps && episode < 4 * steps; ++episode) {
    sim::GeneratorConfig gen;
    gen.num_objects = objects;
    gen.too_wide_fraction = 0.0;
    const sim::GeneratorResult generated = sim::GenerateScene(gen, seed0 + episode, world_spec);
    sim::SimWorld world(generated.scene);
    sim::SyntheticKinect kinect(world.model(), sim::KinectConfig{}, EpisodeKinectSeed(seed0 + episode));
    sim::SimBackend backend(&world, {}, [&](sim::SimWorld& w) { return kinect.Capture(w.data()); });
    sim::SimGroundTruth truth(&world);
    const control::Kinematics kinematics;
    control::Executor executor(&backend, &truth, &kinematics, generated.scene.world, config);
    executor.on_step = [&](const control::EpisodeRecord&, const control::StepArtifacts& a) {
      if (!a.state || static_cast<int>(samples.size()) >= steps) return;  // the closing call, or enough
      samples.push_back({static_cast<int>(samples.size()) + 1, episode, RssMib()});
      const Sample& s = samples.back();
      if (s.step == 1 || s.step % 10 == 0)
        std::fprintf(stderr, "bench memory: step %d (episode %d): RSS %.1f MiB\n", s.step, episode, s.rss_mib);
    };
    control::EpisodeRecord record;
    executor.Run(&record);
  }
  if (samples.empty()) throw Error("bench memory: no step was executed in " + std::to_string(episode) + " episodes");
  if (args.Has("out")) {
    std::string text;
    for (const auto& s : samples)
      text += nlohmann::json({{"step", s.step}, {"episode", s.episode}, {"rss_mib", s.rss_mib}}).dump() + "\n";
    WriteTextFile(args.Str("out", ""), text);
  }
  std::printf("bench memory: %zu steps in %d episodes of %d objects (seeds %llu..%llu, perception %s), one process\n",
              samples.size(), episode, objects, static_cast<unsigned long long>(seed0),
              static_cast<unsigned long long>(seed0 + episode - 1), config_json["perception"].get<std::string>().c_str());
  std::printf("  %-10s %10s\n", "step", "RSS [MiB]");
  std::printf("  %-10s %10.1f\n", "start", rss_start);
  for (const auto& s : samples)
    if (s.step == 1 || s.step == 10 || s.step % 50 == 0 || s.step == static_cast<int>(samples.size()))
      std::printf("  %-10d %10.1f\n", s.step, s.rss_mib);
  double peak = 0.0;
  for (const auto& s : samples) peak = std::max(peak, s.rss_mib);
  const std::size_t warm = std::min<std::size_t>(49, samples.size() - 1);  // step 50 (or the last)
  const double growth = samples.back().rss_mib - samples[warm].rss_mib;
  const int span = samples.back().step - samples[warm].step;
  const double per_100 = span > 0 ? 100.0 * growth / span : 0.0;
  std::printf("  peak %.1f MiB; from step %d to %d: %+.1f MiB (%+.1f MiB per 100 steps; target < 16: %s)\n", peak,
              samples[warm].step, samples.back().step, growth, per_100, per_100 < 16.0 ? "met" : "MISSED");
  return 0;
}

const bool kRegistered =
    RegisterBench({"memory", "resident memory over many steps in one process (leaks over time)", kHelp, &Run});

}  // namespace
}  // namespace declutter::tools
