// `declutter bench episodes`: the product's targets over seeded random scenes (issue 8).

#include <cstdio>
#include <cstdlib>

#include "common/json_reader.h"
#include "tools/batch_summary.h"
#include "tools/cli.h"
#include "tools/planner_check.h"
#include "tools/episode_output.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench episodes [--count K] [--objects A..B] [--seed S] [--jobs J] [--out DIR]\n"
    "                                [--perception M] [--push M] [--planner P] [--search A]\n"
    "                                [--fast-downward PATH] [--too-wide F]\n\n"
    "Runs K seeded random clearing episodes (default 100 scenes of 3..10 objects within reach,\n"
    "seeds S..S+K-1, 2 parallel processes) like `declutter batch`, then compares the summary with\n"
    "the targets: >= 95% of objects removed, <= 1.3 actions per object, <= 0.2 disturbances per\n"
    "action, no episode hung or crashed, <= 2 s wall time per action. Output in DIR (default\n"
    "bench_episodes/; its results.jsonl is started afresh).\n\n"
    "The scenes are the generator's clutter (stacks, neighbours 0-3 cm apart) with every object\n"
    "removable: --too-wide 0 by default, because no action of a two-finger gripper removes an\n"
    "object wider than its opening both ways. --too-wide 0.2 gives `declutter run --random`'s\n"
    "default mix, in which such objects stay on the table by design. --planner, --search and\n"
    "--fast-downward as for `declutter run` (exit 6 where --planner fast-downward finds none).\n";

int Run(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"count"}, {"objects"}, {"seed"}, {"jobs"}, {"out"}, {"perception"}, {"push"}, {"planner"}, {"search"},
             {"fast-downward"}, {"too-wide"}},
            "bench episodes");
  args.RequirePositional(0, "no positional arguments");
  BatchOptions o;
  o.count = static_cast<int>(args.IntInRange("count", 100, 1, 100000));
  std::tie(o.objects_min, o.objects_max) = args.Range("objects", {3, 10});
  o.seed = args.Seed("seed", 0);
  o.jobs = static_cast<int>(args.IntInRange("jobs", 2, 1, 64));
  o.out = args.Str("out", "bench_episodes");
  for (const char* opt : {"perception", "push", "planner", "search", "fast-downward"})
    if (args.Has(opt)) o.run_options.insert(o.run_options.end(), {std::string("--") + opt, args.Str(opt, "")});
  if (const std::string missing = MissingPlannerMessage(args.Str("planner", "builtin"), args.Str("fast-downward", ""));
      !missing.empty()) {
    std::fprintf(stderr, "declutter bench episodes: --planner fast-downward: %s\n", missing.c_str());
    return static_cast<int>(ExitCode::kUnavailable);
  }
  const std::string too_wide = args.Str("too-wide", "0");
  o.run_options.insert(o.run_options.end(), {"--too-wide", too_wide});
  MakeDirectories(o.out);
  WriteTextFile(o.out + "/results.jsonl", "");
  const BatchSummary s = RunEpisodesBatch(o);
  std::printf("%s\n", FormatSummary(s).c_str());
  const nlohmann::json j = SummaryJson(s);
  auto row = [](const char* metric, double value, const char* target, bool ok) {
    std::printf("  %-30s %10.3f   target %-8s %s\n", metric, value, target, ok ? "met" : "MISSED");
  };
  std::printf("targets (issue 8), %d episodes of %d..%d objects, seeds %llu..%llu, too-wide share %s:\n", s.episodes,
              o.objects_min, o.objects_max, static_cast<unsigned long long>(o.seed),
              static_cast<unsigned long long>(o.seed + o.count - 1), too_wide.c_str());
  const double removed = j["removed_fraction"], apo = j["actions_per_object"], dpa = j["disturbances_per_action"],
               wpa = j["wall_time_per_action_s"];
  row("objects removed [fraction]", removed, ">= 0.95", removed >= 0.95);
  row("actions per object", apo, "<= 1.3", apo <= 1.3);
  row("disturbances per action", dpa, "<= 0.2", dpa <= 0.2);
  row("episodes crashed or hung", s.crashed, "0", s.crashed == 0);
  row("wall time per action [s]", wpa, "<= 2.0", wpa <= 2.0);
  return 0;
}

const bool kRegistered = RegisterBench({"episodes", "full clearing episodes over seeded random scenes", kHelp, &Run});

}  // namespace
}  // namespace declutter::tools
