#pragma once
/// @file
/// Faults in long batches (README "Faults in long batches"): how `declutter batch` records an
/// episode whose process ended without finishing its record, so that each fault is recorded as what
/// it was and the batch goes on.

#include <nlohmann/json.hpp>

#include <string>

namespace declutter::tools {

/// True for the outcomes `declutter run` writes when an episode ends normally (cleared, no_plan,
/// action_budget, ...): the record is complete.
bool IsFinishedOutcome(const std::string& outcome);

/// Refines the results.jsonl line of an episode whose record was not finished (outcome "running",
/// "crashed", "no_record", "unreadable_record"): "write_error" when its output could not be written
/// (the file system of `dir` is full, or the log says "cannot write"), "bad_input" for exit code 2
/// (an unreadable scene or config), "crashed" for any other exit or a signal (with "signal").
/// Adds "error": the last line of DIR/log.txt (the episode's own message), where there is one (for
/// a write error without a log line: that the disk under DIR was full).
/// Lines of finished episodes and of episodes killed at their time-out are left as they are.
void ClassifyUnfinishedEpisode(const std::string& dir, nlohmann::json* line);

/// True when the file system holding `path` has less than `min_free_bytes` left for unprivileged
/// writes (statvfs), i.e. writes there fail with "no space left on device".
bool FileSystemFull(const std::string& path, double min_free_bytes = 64 * 1024);

}  // namespace declutter::tools
