#pragma once
/// @file
/// The check that `run`, `batch` and `bench episodes` make before any episode starts: with
/// `--planner fast-downward` the program must be there (exit 6 otherwise, README "Exit codes").

#include <string>

namespace declutter::tools {

/// "" when `planner` is not "fast-downward" or Fast Downward is found (`fd_path`, else
/// $DECLUTTER_FAST_DOWNWARD, else PATH); otherwise the message saying where it was looked for.
std::string MissingPlannerMessage(const std::string& planner, const std::string& fd_path);

}  // namespace declutter::tools
