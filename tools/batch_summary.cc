#include "tools/batch_summary.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"
#include "common/json_reader.h"

namespace declutter::tools {

void AddEpisode(const nlohmann::json& line, BatchSummary* s) {
  ++s->episodes;
  const std::string outcome = line.value("outcome", std::string("unknown"));
  s->outcomes.push_back(outcome);
  if (!line.contains("metrics") || !line["metrics"].is_object()) {
    ++s->crashed;
    return;
  }
  const nlohmann::json& m = line["metrics"];
  auto get = [&](const char* key) { return m.value(key, 0); };
  if (outcome == "cleared") ++s->cleared;
  s->objects += get("objects_start");
  s->removed += get("removed");
  s->dropped += get("dropped");
  s->grasps += get("grasps");
  s->pushes += get("pushes");
  s->actions += get("grasps") + get("pushes");
  s->failed_grasps += get("failed_grasps");
  s->backtracks += get("backtracks");
  s->disturbances += get("disturbances");
  s->loop_breaks += get("loop_breaks");
  s->relaxed_actions += get("relaxed_actions");
  s->wall_time_s += m.value("wall_time_s", 0.0);
  if (m.contains("stage_time_s") && m["stage_time_s"].is_object()) {
    for (auto it = m["stage_time_s"].begin(); it != m["stage_time_s"].end(); ++it) {
      bool found = false;
      for (auto& [name, t] : s->stage_time_s) {
        if (name == it.key()) {
          t += it.value().get<double>();
          found = true;
        }
      }
      if (!found) s->stage_time_s.emplace_back(it.key(), it.value().get<double>());
    }
  }
}

void AddResultsFile(const std::string& path, BatchSummary* summary) {
  std::ifstream in(path);
  if (!in) throw BadInput(path + ": cannot open results file");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    AddEpisode(ParseJson(line, path + ":" + std::to_string(number)), summary);
  }
}

namespace {
double Ratio(double a, double b) { return b > 0 ? a / b : 0.0; }
}  // namespace

std::string FormatSummary(const BatchSummary& s) {
  std::ostringstream os;
  char buf[256];
  auto row = [&](const char* name, const std::string& value) {
    std::snprintf(buf, sizeof buf, "  %-34s %s\n", name, value.c_str());
    os << buf;
  };
  auto num = [&](const char* fmt, double v) {
    std::snprintf(buf, sizeof buf, fmt, v);
    return std::string(buf);
  };
  std::map<std::string, int> by_outcome;
  for (const auto& o : s.outcomes) ++by_outcome[o];
  std::string outcomes;
  for (const auto& [o, n] : by_outcome) outcomes += (outcomes.empty() ? "" : ", ") + o + " " + std::to_string(n);
  os << "episodes: " << s.episodes << " (" << outcomes << ")\n";
  row("objects removed", num("%.1f %%", 100 * Ratio(s.removed, s.objects)) + " (" + std::to_string(s.removed) + " of " +
                             std::to_string(s.objects) + ")");
  row("episodes fully cleared", num("%.1f %%", 100 * Ratio(s.cleared, s.episodes)));
  row("objects dropped off the table", std::to_string(s.dropped));
  row("mean actions per object", num("%.2f", Ratio(s.actions, s.objects)) + " (" + std::to_string(s.grasps) +
                                     " grasps, " + std::to_string(s.pushes) + " pushes)");
  row("disturbances per action", num("%.3f", Ratio(s.disturbances, s.actions)));
  row("failed grasps", std::to_string(s.failed_grasps));
  row("backtracks", std::to_string(s.backtracks));
  row("push loops broken", std::to_string(s.loop_breaks));
  row("actions on a relaxed rung", std::to_string(s.relaxed_actions));
  row("episodes crashed or killed", std::to_string(s.crashed));
  row("mean wall time per action", num("%.2f s", Ratio(s.wall_time_s, s.actions)));
  for (const auto& [name, t] : s.stage_time_s)
    row(("  time in " + name + " per action").c_str(), num("%.3f s", Ratio(t, s.actions)));
  return os.str();
}

nlohmann::json SummaryJson(const BatchSummary& s) {
  nlohmann::json j = {{"episodes", s.episodes},     {"crashed", s.crashed},
                      {"cleared", s.cleared},       {"objects", s.objects},
                      {"removed", s.removed},       {"dropped", s.dropped},
                      {"actions", s.actions},       {"grasps", s.grasps},
                      {"pushes", s.pushes},         {"failed_grasps", s.failed_grasps},
                      {"backtracks", s.backtracks}, {"disturbances", s.disturbances},
                      {"loop_breaks", s.loop_breaks}, {"relaxed_actions", s.relaxed_actions},
                      {"wall_time_s", s.wall_time_s},
                      {"removed_fraction", Ratio(s.removed, s.objects)},
                      {"cleared_fraction", Ratio(s.cleared, s.episodes)},
                      {"actions_per_object", Ratio(s.actions, s.objects)},
                      {"disturbances_per_action", Ratio(s.disturbances, s.actions)},
                      {"wall_time_per_action_s", Ratio(s.wall_time_s, s.actions)}};
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [name, t] : s.stage_time_s) stages[name] = t;
  j["stage_time_s"] = stages;
  j["outcomes"] = s.outcomes;
  return j;
}

}  // namespace declutter::tools
