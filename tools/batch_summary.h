#pragma once
/// @file
/// Summaries of episode batches (`declutter batch`, `declutter merge`, `declutter bench episodes`):
/// one JSON line per episode in results.jsonl, aggregated into one table with 95% intervals.
///
/// Every started episode is counted. One that finished (its record has an ordinary outcome and
/// metrics) counts with its metrics. One that crashed, was killed on its time-out, left no or an
/// unreadable record, or was interrupted (its batch was killed while it ran: an episode directory
/// without a results line) counts as such, and its scene's objects stay in the denominators as not
/// removed: objects_start / removable_start from its record's metrics where the record has them,
/// else the batch's object count for its seed, all counted as removable.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/stats.h"

namespace declutter::tools {

/// One episode as the summary counts it.
struct EpisodeTally {
  std::uint64_t seed = 0;
  std::string outcome;           ///< the record's outcome, or how the process ended (crashed, killed_timeout, ...)
  bool finished = false;         ///< ended on its own with a record and metrics (any outcome)
  bool cleared = false;          ///< outcome "cleared" (ground truth: nothing left on the table)
  bool removable_known = false;  ///< the record had removable_start (else every object counts as removable)
  int objects = 0, removable = 0, removed = 0, removed_removable = 0;
  int actions = 0, grasps = 0, pushes = 0, failed_grasps = 0, backtracks = 0, disturbances = 0;
  int loop_breaks = 0, relaxed_actions = 0, dropped = 0;
  double wall_time_s = 0;
};

/// Aggregate of many episodes' results.jsonl lines.
struct BatchSummary {
  int episodes = 0;             ///< episodes summarised (every started one)
  int crashed = 0;              ///< episodes that did not finish: crashed, killed, no/unreadable record, interrupted
  int cleared = 0;              ///< episodes with outcome "cleared"
  int objects = 0;              ///< objects at start, summed
  int removable = 0;            ///< of those, removable (ground truth)
  int removed = 0;              ///< objects in the bin at the end, summed (0 for unfinished episodes)
  int removed_removable = 0;    ///< removable objects in the bin at the end
  int dropped = 0;              ///< objects that fell off the table, summed
  int actions = 0;              ///< executed actions (grasps + pushes), summed
  int grasps = 0;               ///< executed grasps
  int pushes = 0;               ///< executed pushes
  int failed_grasps = 0;        ///< grasps after which the object was not in the bin
  int backtracks = 0;           ///< infeasible first actions replanned
  int disturbances = 0;         ///< non-target objects moved > 2 cm or turned > 15 deg by an action
  int loop_breaks = 0;          ///< push loops detected and broken
  int relaxed_actions = 0;      ///< actions planned on a relaxed rung of the fallback ladder
  int removable_unknown = 0;    ///< episodes whose record has no removable counts (older records)
  int counted_from_batch = 0;   ///< unfinished episodes whose objects come from the batch's count (no metrics)
  double wall_time_s = 0;       ///< total wall time of all episodes
  std::vector<std::pair<std::string, double>> stage_time_s;  ///< total time per stage, in stage order
  std::vector<std::string> outcomes;  ///< outcome of each episode, in order
  std::vector<EpisodeTally> tallies;  ///< each episode, in order
};

/// Bootstrap settings of every summary: fixed, so that the same results give the same intervals.
constexpr int kBootstrapResamples = 2000;
constexpr std::uint64_t kBootstrapSeed = 1;

/// Outcomes of episodes that did not finish on their own (results.jsonl "outcome").
bool IsUnfinishedOutcome(const std::string& outcome);

/// How one results.jsonl line counts (see the file comment).
EpisodeTally TallyLine(const nlohmann::json& line);
/// Adds one results.jsonl line (an episode's summary object) to `summary`.
void AddEpisode(const nlohmann::json& line, BatchSummary* summary);
/// Reads every line of a results.jsonl file into `summary`; throws BadInput naming file and line.
void AddResultsFile(const std::string& path, BatchSummary* summary);

/// Episodes per outcome.
std::map<std::string, int> OutcomeCounts(const BatchSummary& summary);

/// A rate with its 95% intervals: Wilson (where the rate is a proportion of independent trials:
/// per object, per episode) and the percentile bootstrap over scenes.
struct Rate {
  double value = 0;
  double numerator = 0, denominator = 0;
  Interval wilson;     ///< invalid where the rate is not a proportion (actions per object)
  Interval bootstrap;  ///< resampling scenes (kBootstrapResamples, kBootstrapSeed)
};
/// The summary's rates, by name: removed_fraction (over all objects), removed_removable_fraction,
/// cleared_fraction, actions_per_object, disturbances_per_action, failed_grasp_fraction.
std::vector<std::pair<std::string, Rate>> SummaryRates(const BatchSummary& summary);

/// "91.2 % [88.1, 93.6] Wilson, [86.0, 95.3] bootstrap" style text of a rate (percent or plain).
std::string FormatRate(const Rate& rate, bool percent, const char* value_format = nullptr);

/// The summary as a printable table (episodes per outcome; objects removed over all and over
/// removable objects, episodes cleared, actions per object, disturbances per action with 95%
/// intervals; failed grasps, time per stage).
std::string FormatSummary(const BatchSummary& summary);
/// The summary as JSON (for summary.json): totals, rates with intervals ("intervals"), outcomes.
nlohmann::json SummaryJson(const BatchSummary& summary);

}  // namespace declutter::tools
