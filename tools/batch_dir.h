#pragma once
/// @file
/// Batch directories (`declutter batch`, `merge`, `bench episodes`): what a batch runs, how its
/// configuration is fingerprinted, how a directory is read back (interrupted episodes included),
/// and how several are merged or two compared.
///
/// A batch directory holds batch.json (format, configuration and its hash, the seeds it covers as
/// "parts": seed, count, shard, shards), results.jsonl (one line per ended episode, never two for a
/// seed), summary.json, and episodes/seed_<S>/ (each episode's record and log).

#include <nlohmann/json.hpp>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "tools/batch_summary.h"

namespace declutter::tools {

constexpr const char* kBatchFormat = "declutter-batch-1";

/// What `declutter batch` runs.
struct BatchOptions {
  int count = 1;                          ///< episodes in the whole batch
  int objects_min = 3, objects_max = 10;  ///< objects per scene, drawn per episode from its seed
  std::uint64_t seed = 0;                 ///< episode i uses seed + i
  std::string out;                        ///< output directory
  int jobs = 1;                           ///< episodes run in parallel (one process each)
  int shard = 0, shards = 1;              ///< run only episodes with i % shards == shard
  double episode_timeout_s = 900.0;       ///< an episode's process is killed after this long
  bool retry_failed = false;              ///< re-run episodes recorded as crashed or killed
  std::vector<std::string> run_options;   ///< extra `declutter run` options, as tokens
  /// Scene files (batch --scenes): episode i runs scenes[i] with seed + i instead of a random scene
  /// (count = scenes.size(); objects_min/max unused). Empty: random scenes.
  std::vector<std::string> scenes;
};

/// The scene files of `batch --scenes DIR`: DIR's `*.json` files, sorted by name, without the
/// regression suite's `*.expect.json`. Throws BadInput if DIR cannot be read or holds none.
std::vector<std::string> SceneFilesIn(const std::string& dir);

/// Runs the batch into options.out (resuming what is there; progress on stderr; out/summary.json at
/// the end, over every episode of the directory). Throws BadInput for a configuration other than
/// the directory's, a held lock, or run options an episode refused.
BatchSummary RunEpisodesBatch(const BatchOptions& options);

/// One `declutter run` option that batch and bench pass on to every episode.
struct ForwardedOption {
  std::string name;            ///< without dashes
  bool takes_value = true;
  bool file = false;           ///< a config file (executor, Kinect, generator): its contents go into the configuration
  bool affects_results = true; ///< false: left out of the configuration hash (--images, --video)
};
const std::vector<ForwardedOption>& RunOptionsForwarded();

/// The configuration that decides every episode's result: objects range, run options (values as
/// given) and the executor config files' contents (validated). Throws BadInput naming a bad file.
nlohmann::json BatchConfig(const BatchOptions& options);
/// Throws BadInput (naming `dir` and the differences) unless `recorded` (the directory's
/// batch.json) and `wanted` have the same configuration and the same seeds/shard.
void CheckSameBatch(const nlohmann::json& recorded, const nlohmann::json& wanted, const std::string& dir);
/// "run.--push: fixed | until-graspable" lines for what differs between two configurations.
std::vector<std::string> ConfigDifferences(const nlohmann::json& a, const nlohmann::json& b);

/// The number of objects the batch asks for with `seed` (drawn from [lo, hi] with that seed).
int ObjectsForSeed(std::uint64_t seed, int lo, int hi);
/// Adds the record's fingerprints to a results line: effective_config_hash (the executor's
/// effective config, the sensor config and noise), scene_hash, build_revision.
void AddRecordFingerprints(const nlohmann::json& record, nlohmann::json* line);

/// The lines of a results.jsonl ("" lines skipped; a missing file gives none). A last line that
/// does not parse and has no newline (torn by a kill) is dropped when `tolerate_torn_tail`; any
/// other bad line throws BadInput naming file and line.
std::vector<nlohmann::json> ReadResultsLines(const std::string& path, bool tolerate_torn_tail);
std::size_t CountNonEmptyLines(const std::string& path);

/// A batch directory read back.
struct BatchDir {
  std::string dir;
  nlohmann::json batch;              ///< batch.json (null for an older batch without one)
  std::vector<nlohmann::json> lines; ///< results.jsonl, then one "interrupted" line (with "scanned": true)
                                     ///< per episode directory that has no results line
  std::set<std::uint64_t> expected;  ///< the seeds batch.json's parts cover
};
/// Reads DIR (throws BadInput if it holds neither results.jsonl nor batch.json).
BatchDir LoadBatchDir(const std::string& dir);
/// Throws BadInput naming the seed and the directories if a seed has two lines.
void CheckNoDuplicates(const std::vector<BatchDir>& dirs);

/// Several batch directories merged.
struct MergeResult {
  std::vector<nlohmann::json> lines;       ///< every line, sorted by seed; "dir" as seen from the cwd
  nlohmann::json batch;                    ///< the merged batch.json (configuration, all parts)
  std::vector<std::string> missing;        ///< one message per directory with expected seeds lacking a result
  std::vector<std::uint64_t> missing_seeds;
  std::vector<std::string> notes;          ///< unchecked configurations, different builds
};
/// Throws BadInput on a duplicate seed or different configurations (batch.json config hashes, or
/// the episodes' effective config hashes), naming the directories and the differences.
MergeResult MergeBatchDirs(const std::vector<BatchDir>& dirs);

/// The paired per-seed comparison of arms A and B (`merge --compare`).
std::string FormatComparison(const BatchDir& a, const BatchDir& b);

}  // namespace declutter::tools
