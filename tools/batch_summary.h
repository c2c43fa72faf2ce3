#pragma once
/// @file
/// Summaries of episode batches (`declutter batch`, `declutter merge`, `declutter bench episodes`):
/// one JSON line per episode in results.jsonl, aggregated into one table.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace declutter::tools {

/// Aggregate of many episodes' results.jsonl lines.
struct BatchSummary {
  int episodes = 0;             ///< episodes summarised
  int crashed = 0;              ///< episodes whose process crashed or was killed (no metrics)
  int cleared = 0;              ///< episodes that ended with the table clear
  int objects = 0;              ///< objects at start, summed
  int removed = 0;              ///< objects in the bin at the end, summed
  int dropped = 0;              ///< objects that fell off the table, summed
  int actions = 0;              ///< executed actions (grasps + pushes), summed
  int grasps = 0;               ///< executed grasps
  int pushes = 0;               ///< executed pushes
  int failed_grasps = 0;        ///< grasps after which the object was not in the bin
  int backtracks = 0;           ///< infeasible first actions replanned
  int disturbances = 0;         ///< non-target objects moved > 2 cm or turned > 15 deg by an action
  int loop_breaks = 0;          ///< push loops detected and broken
  int relaxed_actions = 0;      ///< actions planned on a relaxed rung of the fallback ladder
  double wall_time_s = 0;       ///< total wall time of all episodes
  std::vector<std::pair<std::string, double>> stage_time_s;  ///< total time per stage, in stage order
  std::vector<std::string> outcomes;  ///< outcome of each episode, in order
};

/// What `declutter batch` runs.
struct BatchOptions {
  int count = 1;                          ///< episodes in the whole batch
  int objects_min = 3, objects_max = 10;  ///< objects per scene, drawn per episode from its seed
  std::uint64_t seed = 0;                 ///< episode i uses seed + i
  std::string out;                        ///< output directory
  int jobs = 1;                           ///< episodes run in parallel (one process each)
  int shard = 0, shards = 1;              ///< run only episodes with i % shards == shard
  double episode_timeout_s = 900.0;       ///< an episode's process is killed after this long
  std::vector<std::string> run_options;   ///< extra `declutter run` options
};

/// Runs the batch (appending to out/results.jsonl, progress on stderr, out/summary.json at the end).
BatchSummary RunEpisodesBatch(const BatchOptions& options);

/// Adds one results.jsonl line (an episode's summary object) to `summary`.
void AddEpisode(const nlohmann::json& line, BatchSummary* summary);
/// Reads every line of a results.jsonl file into `summary`; throws BadInput naming file and line.
void AddResultsFile(const std::string& path, BatchSummary* summary);
/// The summary as a printable table (objects removed %, episodes cleared %, actions per object,
/// disturbances per action, failed grasps, time per stage).
std::string FormatSummary(const BatchSummary& summary);
/// The summary as JSON (for summary.json).
nlohmann::json SummaryJson(const BatchSummary& summary);

}  // namespace declutter::tools
