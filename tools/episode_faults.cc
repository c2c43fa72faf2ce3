#include "tools/episode_faults.h"

#include <sys/statvfs.h>

#include <fstream>
#include <set>

namespace declutter::tools {

bool IsFinishedOutcome(const std::string& outcome) {
  static const std::set<std::string> kFinished = {"cleared",          "no_plan",        "action_budget",
                                                  "repeated_state",   "wall_time_budget", "sim_time_budget",
                                                  "perception_failed", "backend_failure", "missed_objects"};
  return kFinished.count(outcome) > 0;
}

bool FileSystemFull(const std::string& path, double min_free_bytes) {
  struct statvfs s;
  if (statvfs(path.c_str(), &s) != 0) return false;
  return static_cast<double>(s.f_bavail) * static_cast<double>(s.f_frsize) < min_free_bytes;
}

namespace {

std::string LastLogLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  if (last.size() > 500) last = last.substr(0, 500) + "...";
  return last;
}

}  // namespace

void ClassifyUnfinishedEpisode(const std::string& dir, nlohmann::json* line) {
  nlohmann::json& l = *line;
  const std::string outcome = l.value("outcome", std::string());
  if (IsFinishedOutcome(outcome) || outcome == "killed_timeout") return;
  const std::string error = LastLogLine(dir + "/log.txt");
  if (!error.empty()) l["error"] = error;
  if (l.contains("signal")) {
    l["outcome"] = "crashed";  // killed by a signal (kill -9, a segfault): the record so far stays
  } else if (FileSystemFull(dir) || error.find("cannot write") != std::string::npos) {
    l["outcome"] = "write_error";
    // A disk that was already full when the episode started leaves not even its log: say so.
    if (error.empty()) l["error"] = "No space left on device under " + dir + " (the episode could not write its log)";
  } else if (l.value("exit_code", -1) == 2) {
    l["outcome"] = "bad_input";
  } else {
    l["outcome"] = "crashed";
  }
}

}  // namespace declutter::tools
