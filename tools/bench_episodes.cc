// `declutter bench episodes`: the product's clearing targets over seeded random scenes (issues 8, 15).

#include <ftw.h>

#include <cerrno>

#include <cstdio>
#include <cstdlib>

#include "common/json_reader.h"
#include "tools/batch_dir.h"
#include "tools/batch_summary.h"
#include "tools/cli.h"
#include "tools/planner_check.h"
#include "tools/episode_output.h"

namespace declutter::tools {
namespace {

int RemoveEntry(const char* path, const struct stat*, int, struct FTW*) { return std::remove(path); }

constexpr const char* kHelp =
    "usage: declutter bench episodes [--count K] [--objects A..B] [--seed S] [--jobs J] [--out DIR]\n"
    "                                [--object-set default|thesis] [--perception M] [--push M]\n"
    "                                [--planner P] [--search A] [--fast-downward PATH] [--too-wide F]\n"
    "                                [--episode-timeout SEC]\n\n"
    "Runs K seeded random clearing episodes (default 100 scenes of 3..10 objects within reach, 3..7\n"
    "with --object-set thesis,\n"
    "seeds S..S+K-1, 2 parallel processes) like `declutter batch`, on the generator's default mix\n"
    "(the same scenes as `declutter run --random N --seed S`, borderline and too-wide objects\n"
    "included; --object-set thesis: the thesis' lab objects in small clusters), then checks the\n"
    "targets:\n"
    "  >= 97% of removable objects removed (>= 95% with --object-set thesis),\n"
    "  <= 0.1 disturbances per action,\n"
    "  no episode crashed, killed on its time-out or lost (every started episode is counted; its\n"
    "  objects count as not removed).\n"
    "Removal is shown over removable objects (ground truth: the narrow side fits the gripper) and\n"
    "over all objects, each with 95% intervals (Wilson per object; bootstrap over scenes, fixed\n"
    "seed). A target counts as met on the measured value; the intervals say how far the figure can\n"
    "be trusted. Also reported, without a target: actions per object, wall time per action.\n"
    "Output in DIR (default bench_episodes/), started afresh (its results and episodes are removed\n"
    "first). Like every bench, it reports the targets and exits 0; bad options exit 2. --planner,\n"
    "--search and --fast-downward as for `declutter run` (exit 6 where --planner fast-downward finds none).\n";

int Run(const std::vector<std::string>& tokens) {
  Args args(tokens,
            {{"count"}, {"objects"}, {"seed"}, {"jobs"}, {"out"}, {"perception"}, {"push"}, {"planner"}, {"search"},
             {"fast-downward"}, {"too-wide"}, {"object-set"}, {"episode-timeout"}},
            "bench episodes");
  args.RequirePositional(0, "no positional arguments");
  BatchOptions o;
  o.count = static_cast<int>(args.IntInRange("count", 100, 1, 100000));
  const bool thesis_set = args.Str("object-set", "default") == "thesis";
  // The thesis' worlds held 3-7 objects; the default mix 3-10.
  std::tie(o.objects_min, o.objects_max) = args.Range("objects", {3, thesis_set ? 7 : 10});
  if (o.objects_min < 1 || o.objects_max > 20 || o.objects_min > o.objects_max)
    throw BadInput("declutter bench episodes: --objects must be A..B with 1 <= A <= B <= 20");
  o.seed = args.Seed("seed", 0);
  o.jobs = static_cast<int>(args.IntInRange("jobs", 2, 1, 64));
  o.out = args.Str("out", "bench_episodes");
  o.episode_timeout_s = args.Double("episode-timeout", 900.0);
  if (!(o.episode_timeout_s > 0)) throw BadInput("declutter bench episodes: --episode-timeout must be > 0 seconds");
  const std::string object_set = args.Choice("object-set", "default", {"default", "thesis"});
  for (const char* opt : {"perception", "push", "planner", "search", "fast-downward", "too-wide"})
    if (args.Has(opt)) o.run_options.insert(o.run_options.end(), {std::string("--") + opt, args.Str(opt, "")});
  if (const std::string missing = MissingPlannerMessage(args.Str("planner", "builtin"), args.Str("fast-downward", ""));
      !missing.empty()) {
    std::fprintf(stderr, "declutter bench episodes: --planner fast-downward: %s\n", missing.c_str());
    return static_cast<int>(ExitCode::kUnavailable);
  }
  if (args.Has("object-set")) o.run_options.insert(o.run_options.end(), {"--object-set", object_set});
  // A fresh start: a benchmark measures this build on these seeds, not a resumed mix of builds.
  MakeDirectories(o.out);
  for (const char* f : {"/results.jsonl", "/batch.json", "/summary.json", "/results.replaced.jsonl"})
    std::remove((o.out + f).c_str());
  const std::string episodes = o.out + "/episodes";
  if (nftw(episodes.c_str(), RemoveEntry, 16, FTW_DEPTH | FTW_PHYS) != 0 && errno != ENOENT)
    throw Error(episodes + ": cannot remove the previous run's episodes");
  const BatchSummary s = RunEpisodesBatch(o);
  std::printf("%s\n", FormatSummary(s).c_str());
  Rate removable, all, disturbances, actions;
  for (const auto& [name, r] : SummaryRates(s)) {
    if (name == "removed_removable_fraction") removable = r;
    if (name == "removed_fraction") all = r;
    if (name == "disturbances_per_action") disturbances = r;
    if (name == "actions_per_object") actions = r;
  }
  const double removal_target = object_set == "thesis" ? 0.95 : 0.97;
  bool all_met = true;
  auto row = [&](const char* metric, const std::string& value, const char* target, bool ok, bool is_target = true) {
    std::printf("  %-34s %-60s %-8s %s\n", metric, value.c_str(), target, is_target ? (ok ? "met" : "MISSED") : "");
    if (is_target && !ok) all_met = false;
  };
  std::printf("targets (issue 15), %d episodes of %d..%d objects, seeds %llu..%llu, object set %s%s:\n", s.episodes,
              o.objects_min, o.objects_max, static_cast<unsigned long long>(o.seed),
              static_cast<unsigned long long>(o.seed + o.count - 1), object_set.c_str(),
              args.Has("too-wide") ? (", too-wide share " + args.Str("too-wide", "")).c_str() : "");
  char target[32];
  std::snprintf(target, sizeof target, ">= %.0f %%", 100 * removal_target);
  row("removable objects removed", FormatRate(removable, true), target, removable.value >= removal_target);
  row("all objects removed", FormatRate(all, true), "", true, false);
  row("disturbances per action", FormatRate(disturbances, false), "<= 0.1", disturbances.value <= 0.1);
  const auto by_outcome = OutcomeCounts(s);
  std::string failures;
  for (const auto& [outcome, n] : by_outcome)
    if (IsUnfinishedOutcome(outcome)) failures += (failures.empty() ? "" : ", ") + outcome + " " + std::to_string(n);
  row("episodes crashed, hung or lost", std::to_string(s.crashed) + (failures.empty() ? "" : " (" + failures + ")"), "0",
      s.crashed == 0);
  row("actions per object", FormatRate(actions, false, "%.2f"), "", true, false);
  char wpa[32];
  std::snprintf(wpa, sizeof wpa, "%.2f s", s.actions > 0 ? s.wall_time_s / s.actions : 0.0);
  row("wall time per action", wpa, "", true, false);
  std::printf("  (intervals 95%%: Wilson per object; bootstrap over scenes, %d resamples, seed %llu)\n",
              kBootstrapResamples, static_cast<unsigned long long>(kBootstrapSeed));
  std::printf("%s\n", all_met ? "all targets met" : "some target MISSED");
  return 0;
}

const bool kRegistered = RegisterBench({"episodes", "full clearing episodes over seeded random scenes", kHelp, &Run});

}  // namespace
}  // namespace declutter::tools
