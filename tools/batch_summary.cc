#include "tools/batch_summary.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/json_reader.h"

namespace declutter::tools {

bool IsUnfinishedOutcome(const std::string& outcome) {
  return outcome == "crashed" || outcome == "killed_timeout" || outcome == "no_record" || outcome == "unreadable_record" ||
         outcome == "interrupted" || outcome == "running" || outcome == "unknown" || outcome == "write_error" ||
         outcome == "bad_input";
}

EpisodeTally TallyLine(const nlohmann::json& line) {
  EpisodeTally t;
  t.seed = line.value("seed", std::uint64_t{0});
  t.outcome = line.value("outcome", std::string("unknown"));
  const bool has_metrics = line.contains("metrics") && line["metrics"].is_object();
  const nlohmann::json m = has_metrics ? line["metrics"] : nlohmann::json::object();
  auto get = [&](const char* key) { return m.contains(key) && m[key].is_number() ? m[key].get<int>() : 0; };
  const bool has_counts = m.contains("objects_start") && m["objects_start"].is_number();
  t.finished = !IsUnfinishedOutcome(t.outcome) && has_counts;
  if (!t.finished && (t.outcome == "running" || t.outcome == "unknown" || !IsUnfinishedOutcome(t.outcome)))
    t.outcome = "crashed";  // the process ended, but its record never finished ("running", no metrics)
  t.cleared = t.finished && t.outcome == "cleared";
  if (has_counts) {
    t.objects = get("objects_start");
    t.removable_known = m.contains("removable_start") && m["removable_start"].is_number();
    t.removable = t.removable_known ? get("removable_start") : t.objects;
  } else {
    // No record metrics: the batch's own object count for this seed, every object counted as removable.
    t.objects = line.value("objects", 0);
    t.removable = t.objects;
    t.removable_known = false;
  }
  if (t.finished) {
    t.removed = get("removed");
    t.removed_removable = t.removable_known && m.contains("removed_removable") ? get("removed_removable") : t.removed;
    t.dropped = get("dropped");
  }
  // Actions are counted as far as the record got (an unfinished episode's are what it did before it
  // died), so that disturbances per action do not lose the actions of failed episodes.
  t.grasps = get("grasps");
  t.pushes = get("pushes");
  t.actions = t.grasps + t.pushes;
  t.failed_grasps = get("failed_grasps");
  t.backtracks = get("backtracks");
  t.disturbances = get("disturbances");
  t.loop_breaks = get("loop_breaks");
  t.relaxed_actions = get("relaxed_actions");
  t.wall_time_s = m.contains("wall_time_s") && m["wall_time_s"].is_number() ? m["wall_time_s"].get<double>()
                                                                              : line.value("process_wall_time_s", 0.0);
  return t;
}

void AddEpisode(const nlohmann::json& line, BatchSummary* s) {
  const EpisodeTally t = TallyLine(line);
  ++s->episodes;
  s->outcomes.push_back(t.outcome);
  if (!t.finished) ++s->crashed;
  if (t.cleared) ++s->cleared;
  if (!t.removable_known) ++s->removable_unknown;
  if (!t.finished && !(line.contains("metrics") && line["metrics"].is_object() && line["metrics"].contains("objects_start")))
    ++s->counted_from_batch;
  s->objects += t.objects;
  s->removable += t.removable;
  s->removed += t.removed;
  s->removed_removable += t.removed_removable;
  s->dropped += t.dropped;
  s->grasps += t.grasps;
  s->pushes += t.pushes;
  s->actions += t.actions;
  s->failed_grasps += t.failed_grasps;
  s->backtracks += t.backtracks;
  s->disturbances += t.disturbances;
  s->loop_breaks += t.loop_breaks;
  s->relaxed_actions += t.relaxed_actions;
  s->wall_time_s += t.wall_time_s;
  s->tallies.push_back(t);
  if (line.contains("metrics") && line["metrics"].is_object() && line["metrics"].contains("stage_time_s") &&
      line["metrics"]["stage_time_s"].is_object()) {
    const nlohmann::json& st = line["metrics"]["stage_time_s"];
    for (auto it = st.begin(); it != st.end(); ++it) {
      if (!it.value().is_number()) continue;
      bool found = false;
      for (auto& [name, time] : s->stage_time_s) {
        if (name == it.key()) {
          time += it.value().get<double>();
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

std::map<std::string, int> OutcomeCounts(const BatchSummary& s) {
  std::map<std::string, int> by_outcome;
  for (const auto& o : s.outcomes) ++by_outcome[o];
  return by_outcome;
}

namespace {

double Ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

// A rate over the episodes: per-episode numerator and denominator picked by `num` / `den`.
template <typename Num, typename Den>
Rate MakeRate(const BatchSummary& s, Num num, Den den, bool proportion, std::uint64_t seed_offset) {
  Rate r;
  std::vector<double> nums, dens;
  // In seed order: the same episodes give the same interval whatever order they finished in.
  std::vector<EpisodeTally> tallies = s.tallies;
  std::stable_sort(tallies.begin(), tallies.end(),
                   [](const EpisodeTally& a, const EpisodeTally& b) { return a.seed < b.seed; });
  for (const auto& t : tallies) {
    nums.push_back(num(t));
    dens.push_back(den(t));
    r.numerator += nums.back();
    r.denominator += dens.back();
  }
  r.value = Ratio(r.numerator, r.denominator);
  if (proportion) r.wilson = WilsonInterval(r.numerator, r.denominator);
  // Each rate resamples with its own fixed seed (kBootstrapSeed + offset): reordering rows cannot
  // change an interval.
  r.bootstrap = BootstrapRatio(nums, dens, kBootstrapResamples, kBootstrapSeed + seed_offset);
  return r;
}

}  // namespace

std::vector<std::pair<std::string, Rate>> SummaryRates(const BatchSummary& s) {
  std::vector<std::pair<std::string, Rate>> rates;
  rates.emplace_back("removed_fraction", MakeRate(s, [](const EpisodeTally& t) { return t.removed; },
                                                  [](const EpisodeTally& t) { return t.objects; }, true, 0));
  rates.emplace_back("removed_removable_fraction",
                     MakeRate(s, [](const EpisodeTally& t) { return t.removed_removable; },
                              [](const EpisodeTally& t) { return t.removable; }, true, 1));
  rates.emplace_back("cleared_fraction", MakeRate(s, [](const EpisodeTally& t) { return t.cleared ? 1 : 0; },
                                                  [](const EpisodeTally&) { return 1; }, true, 2));
  rates.emplace_back("actions_per_object", MakeRate(s, [](const EpisodeTally& t) { return t.actions; },
                                                    [](const EpisodeTally& t) { return t.objects; }, false, 3));
  rates.emplace_back("disturbances_per_action", MakeRate(s, [](const EpisodeTally& t) { return t.disturbances; },
                                                         [](const EpisodeTally& t) { return t.actions; }, false, 4));
  rates.emplace_back("failed_grasp_fraction", MakeRate(s, [](const EpisodeTally& t) { return t.failed_grasps; },
                                                       [](const EpisodeTally& t) { return t.grasps; }, true, 5));
  return rates;
}

std::string FormatRate(const Rate& r, bool percent, const char* value_format) {
  const double k = percent ? 100.0 : 1.0;
  const char* f = value_format ? value_format : (percent ? "%.1f" : "%.3f");
  char buf[96];
  std::string out;
  std::snprintf(buf, sizeof buf, f, k * r.value);
  out = buf;
  if (percent) out += " %";
  auto interval = [&](const Interval& ci, const char* name) {
    if (!ci.valid) return;
    char b[128], lo[32], hi[32];
    std::snprintf(lo, sizeof lo, f, k * ci.lo);
    std::snprintf(hi, sizeof hi, f, k * ci.hi);
    std::snprintf(b, sizeof b, "  [%s, %s] %s", lo, hi, name);
    out += b;
  };
  interval(r.wilson, "Wilson");
  interval(r.bootstrap, "bootstrap");
  return out;
}

std::string FormatSummary(const BatchSummary& s) {
  std::ostringstream os;
  char buf[512];
  auto row = [&](const char* name, const std::string& value) {
    std::snprintf(buf, sizeof buf, "  %-34s %s\n", name, value.c_str());
    os << buf;
  };
  std::string outcomes;
  for (const auto& [o, n] : OutcomeCounts(s)) outcomes += (outcomes.empty() ? "" : ", ") + o + " " + std::to_string(n);
  os << "episodes: " << s.episodes << " (" << (outcomes.empty() ? "none" : outcomes) << ")\n";
  const auto rates = SummaryRates(s);
  auto rate = [&](const char* key) {
    for (const auto& [name, r] : rates)
      if (name == key) return r;
    return Rate{};
  };
  auto counts = [](const Rate& r) {
    return " (" + std::to_string(static_cast<long long>(r.numerator)) + " of " +
           std::to_string(static_cast<long long>(r.denominator)) + ")";
  };
  const Rate removed = rate("removed_fraction"), removable = rate("removed_removable_fraction"),
             cleared = rate("cleared_fraction");
  row("objects removed, of all objects", FormatRate(removed, true) + counts(removed));
  row("objects removed, of removable ones", FormatRate(removable, true) + counts(removable));
  row("episodes fully cleared", FormatRate(cleared, true) + counts(cleared));
  row("objects dropped off the table", std::to_string(s.dropped));
  row("mean actions per object", FormatRate(rate("actions_per_object"), false, "%.2f") + " (" +
                                     std::to_string(s.grasps) + " grasps, " + std::to_string(s.pushes) + " pushes)");
  row("disturbances per action", FormatRate(rate("disturbances_per_action"), false) + " (" +
                                     std::to_string(s.disturbances) + " in " + std::to_string(s.actions) + " actions)");
  row("failed grasps", std::to_string(s.failed_grasps));
  row("backtracks", std::to_string(s.backtracks));
  row("push loops broken", std::to_string(s.loop_breaks));
  row("actions on a relaxed rung", std::to_string(s.relaxed_actions));
  row("episodes not finished", std::to_string(s.crashed) +
                                   (s.crashed > 0 ? " (outcomes above; their objects counted as not removed)" : ""));
  row("mean wall time per action", (std::snprintf(buf, sizeof buf, "%.2f s", Ratio(s.wall_time_s, s.actions)), std::string(buf)));
  for (const auto& [name, t] : s.stage_time_s) {
    char v[64];
    std::snprintf(v, sizeof v, "%.3f s", Ratio(t, s.actions));
    row(("  time in " + name + " per action").c_str(), v);
  }
  os << "  95% intervals: Wilson score per object (per episode for cleared, per grasp for failed grasps); percentile\n"
        "  bootstrap over scenes, "
     << kBootstrapResamples << " resamples, seed " << kBootstrapSeed << ".\n";
  if (s.counted_from_batch > 0)
    os << "  note: " << s.counted_from_batch
       << " unfinished episode(s) left no record metrics: their objects are the batch's count for the seed,\n"
          "  all counted as removable.\n";
  if (s.removable_unknown - s.counted_from_batch > 0)
    os << "  note: " << (s.removable_unknown - s.counted_from_batch)
       << " record(s) have no removable_start (older build): all their objects counted as removable.\n";
  return os.str();
}

nlohmann::json SummaryJson(const BatchSummary& s) {
  nlohmann::json j = {{"episodes", s.episodes},     {"crashed", s.crashed},
                      {"cleared", s.cleared},       {"objects", s.objects},
                      {"removable", s.removable},   {"removed", s.removed},
                      {"removed_removable", s.removed_removable},
                      {"dropped", s.dropped},
                      {"actions", s.actions},       {"grasps", s.grasps},
                      {"pushes", s.pushes},         {"failed_grasps", s.failed_grasps},
                      {"backtracks", s.backtracks}, {"disturbances", s.disturbances},
                      {"loop_breaks", s.loop_breaks}, {"relaxed_actions", s.relaxed_actions},
                      {"removable_unknown", s.removable_unknown},
                      {"counted_from_batch", s.counted_from_batch},
                      {"wall_time_s", s.wall_time_s},
                      {"wall_time_per_action_s", Ratio(s.wall_time_s, s.actions)}};
  nlohmann::json intervals = nlohmann::json::object();
  for (const auto& [name, r] : SummaryRates(s)) {
    j[name] = r.value;
    nlohmann::json ci = {{"value", r.value}, {"numerator", r.numerator}, {"denominator", r.denominator}};
    if (r.wilson.valid) ci["wilson95"] = {r.wilson.lo, r.wilson.hi};
    if (r.bootstrap.valid) ci["bootstrap95"] = {r.bootstrap.lo, r.bootstrap.hi};
    intervals[name] = ci;
  }
  j["intervals"] = intervals;
  j["bootstrap"] = {{"over", "scenes"}, {"resamples", kBootstrapResamples}, {"seed", kBootstrapSeed}, {"level", 0.95}};
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [name, t] : s.stage_time_s) stages[name] = t;
  j["stage_time_s"] = stages;
  std::vector<EpisodeTally> tallies = s.tallies;
  std::stable_sort(tallies.begin(), tallies.end(),
                   [](const EpisodeTally& a, const EpisodeTally& b) { return a.seed < b.seed; });
  nlohmann::json outcomes = nlohmann::json::array();
  for (const auto& t : tallies) outcomes.push_back({{"seed", t.seed}, {"outcome", t.outcome}});
  j["outcomes"] = outcomes;  // per seed, in seed order
  nlohmann::json by = nlohmann::json::object();
  for (const auto& [o, n] : OutcomeCounts(s)) by[o] = n;
  j["episodes_per_outcome"] = by;
  return j;
}

}  // namespace declutter::tools
