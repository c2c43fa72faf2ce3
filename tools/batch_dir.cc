#include "tools/batch_dir.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"
#include "common/hash.h"
#include "common/json_reader.h"
#include "common/rng.h"
#include "common/stats.h"
#include "control/executor.h"
#include "sim/kinect.h"
#include "sim/scene_generator.h"

namespace declutter::tools {

const std::vector<ForwardedOption>& RunOptionsForwarded() {
  static const std::vector<ForwardedOption> options = {
      {"planner"},      {"search"},          {"fast-downward"},      {"perception"},         {"push"},     {"max-actions"},
      {"noise"},        {"config", true, true}, {"executor-config", true, true}, {"kinect-config", true, true},
      {"generator-config", true, true},      {"too-wide"}, {"object-set"},
      {"images", false, false, false},       {"video", false, false, false}};
  return options;
}

nlohmann::json BatchConfig(const BatchOptions& options) {
  nlohmann::json run = nlohmann::json::object(), files = nlohmann::json::object();
  const auto& known = RunOptionsForwarded();
  for (std::size_t i = 0; i < options.run_options.size(); ++i) {
    const std::string& token = options.run_options[i];
    const std::string name = token.rfind("--", 0) == 0 ? token.substr(2) : token;
    auto it = std::find_if(known.begin(), known.end(), [&](const ForwardedOption& o) { return o.name == name; });
    const bool takes_value = it == known.end() ? (i + 1 < options.run_options.size() &&
                                                  options.run_options[i + 1].rfind("--", 0) != 0)
                                               : it->takes_value;
    std::string value;
    if (takes_value) {
      if (i + 1 >= options.run_options.size()) throw BadInput("declutter batch: run option " + token + " needs a value");
      value = options.run_options[++i];
    }
    if (it != known.end() && !it->affects_results) continue;
    if (it != known.end() && it->file) {
      // The file's contents decide the episodes, not its path: validated here, before any episode.
      const nlohmann::json content = LoadJsonFile(value);
      if (name == "kinect-config") {
        ConfigFromJson<sim::KinectConfig>(content, value);
        files["kinect_config"] = content;
      } else if (name == "generator-config") {
        sim::GeneratorConfigOverSet(content, value);
        files["generator_config"] = content;
      } else {
        ConfigFromJson<control::ExecutorConfig>(content, value);
        files["executor_config"] = content;
      }
      continue;
    }
    run["--" + name] = takes_value ? nlohmann::json(value) : nlohmann::json(true);
  }
  if (options.scenes.empty()) return {{"objects", {options.objects_min, options.objects_max}}, {"run", run}, {"files", files}};
  // A batch over scene files: their contents decide the episodes (a file that cannot be read hashes
  // as such; its episode is recorded as bad input).
  nlohmann::json scenes = nlohmann::json::array();
  for (const std::string& path : options.scenes) {
    std::string hash = "unreadable";
    try {
      hash = HashHex(ReadTextFile(path));
    } catch (const Error&) {
    }
    scenes.push_back({{"file", std::filesystem::path(path).filename().string()}, {"content_hash", hash}});
  }
  return {{"scenes", scenes}, {"run", run}, {"files", files}};
}

std::vector<std::string> SceneFilesIn(const std::string& dir) {
  std::error_code ec;
  std::vector<std::string> files;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto ends_with = [&](const std::string& suffix) {
      return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (ends_with(".json") && !ends_with(".expect.json")) files.push_back(it->path().string());
  }
  if (ec) throw BadInput("declutter batch: --scenes " + dir + ": cannot read the folder (" + ec.message() + ")");
  if (files.empty()) throw BadInput("declutter batch: --scenes " + dir + ": no scene files (*.json) in it");
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> ConfigDifferences(const nlohmann::json& a, const nlohmann::json& b) {
  const nlohmann::json fa = a.is_null() ? nlohmann::json::object() : a.flatten();
  const nlohmann::json fb = b.is_null() ? nlohmann::json::object() : b.flatten();
  std::set<std::string> keys;
  for (auto it = fa.begin(); it != fa.end(); ++it) keys.insert(it.key());
  for (auto it = fb.begin(); it != fb.end(); ++it) keys.insert(it.key());
  std::vector<std::string> out;
  for (const auto& k : keys) {
    // flatten() writes an empty object as null: "absent" and null are the same here.
    const std::string va = fa.contains(k) && !fa[k].is_null() ? fa[k].dump() : "(absent)";
    const std::string vb = fb.contains(k) && !fb[k].is_null() ? fb[k].dump() : "(absent)";
    if (va != vb) out.push_back(k + ": " + va + " | " + vb);
  }
  return out;
}

namespace {

std::string Join(const std::vector<std::string>& items, const std::string& sep, std::size_t max_items = 12) {
  std::string out;
  for (std::size_t i = 0; i < items.size() && i < max_items; ++i) out += (i ? sep : "") + items[i];
  if (items.size() > max_items) out += sep + "... (" + std::to_string(items.size() - max_items) + " more)";
  return out;
}

nlohmann::json FirstPart(const nlohmann::json& batch) {
  if (batch.contains("parts") && batch["parts"].is_array() && !batch["parts"].empty()) return batch["parts"][0];
  return nlohmann::json::object();
}

std::string PartText(const nlohmann::json& p) {
  const std::uint64_t seed = p.value("seed", std::uint64_t{0});
  const int count = p.value("count", 0);
  return "shard " + std::to_string(p.value("shard", 0)) + "/" + std::to_string(p.value("shards", 1)) + " of seeds " +
         std::to_string(seed) + ".." + std::to_string(seed + static_cast<std::uint64_t>(std::max(count, 1)) - 1);
}

bool Exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

}  // namespace

void CheckSameBatch(const nlohmann::json& recorded, const nlohmann::json& wanted, const std::string& dir) {
  if (recorded.value("config_hash", std::string()) != wanted.value("config_hash", std::string())) {
    const auto diffs = ConfigDifferences(recorded.value("config", nlohmann::json()), wanted.value("config", nlohmann::json()));
    throw BadInput(dir + "/batch.json: this directory was run with another configuration (config hash " +
                   recorded.value("config_hash", std::string("?")) + ", this run " +
                   wanted.value("config_hash", std::string("?")) + "); differs in (recorded | this run): " +
                   Join(diffs, "; ") + ". Use another --out, or the recorded options.");
  }
  const nlohmann::json a = FirstPart(recorded), b = FirstPart(wanted);
  for (const char* key : {"seed", "shard", "shards"}) {
    if (a.value(key, std::uint64_t{0}) != b.value(key, std::uint64_t{0}))
      throw BadInput(dir + "/batch.json: this directory holds " + PartText(a) + "; this run asks for " + PartText(b) +
                     " (--" + std::string(key == std::string("seed") ? "seed" : "shard") +
                     " differs). Use another --out.");
  }
  if (a.value("count", 0) != b.value("count", 0))
    std::fprintf(stderr, "batch: %s: --count %d (was %d): the batch now covers %s\n", dir.c_str(), b.value("count", 0),
                 a.value("count", 0), PartText(b).c_str());
  if (recorded.value("build_revision", std::string()) != wanted.value("build_revision", std::string()))
    std::fprintf(stderr, "batch: %s: note: recorded with build %s, continued with build %s\n", dir.c_str(),
                 recorded.value("build_revision", std::string("?")).c_str(),
                 wanted.value("build_revision", std::string("?")).c_str());
}

int ObjectsForSeed(std::uint64_t seed, int lo, int hi) {
  Rng rng(seed);
  return static_cast<int>(rng.UniformInt(lo, hi));
}

void AddRecordFingerprints(const nlohmann::json& record, nlohmann::json* line) {
  if (record.contains("effective_config"))
    (*line)["effective_config_hash"] = HashHex(record["effective_config"].dump() + "|" +
                                               record.value("kinect", nlohmann::json()).dump() + "|" +
                                               record.value("noise", nlohmann::json()).dump());
  if (record.contains("scene_hash")) (*line)["scene_hash"] = record["scene_hash"];
  if (record.contains("build_revision")) (*line)["build_revision"] = record["build_revision"];
}

std::vector<nlohmann::json> ReadResultsLines(const std::string& path, bool tolerate_torn_tail) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(path, std::ios::binary);
  if (!in) return lines;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = 0;
  int number = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    const bool last = end == std::string::npos;
    const std::string line = text.substr(pos, last ? std::string::npos : end - pos);
    pos = last ? text.size() : end + 1;
    ++number;
    if (line.empty()) continue;
    try {
      nlohmann::json j = nlohmann::json::parse(line);
      if (!j.is_object() || !j.contains("seed") || !j["seed"].is_number_unsigned())
        throw BadInput(path + ":" + std::to_string(number) + ": not an episode line (no \"seed\")");
      lines.push_back(std::move(j));
    } catch (const nlohmann::json::parse_error& e) {
      if (last && tolerate_torn_tail) {
        std::fprintf(stderr, "batch: %s:%d: dropped a torn last line (its episode counts as not recorded)\n",
                     path.c_str(), number);
        break;
      }
      throw BadInput(path + ":" + std::to_string(number) + ": not JSON: " + e.what());
    }
  }
  return lines;
}

std::size_t CountNonEmptyLines(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line))
    if (!line.empty()) ++n;
  return n;
}

BatchDir LoadBatchDir(const std::string& dir) {
  BatchDir d;
  d.dir = dir;
  const bool has_batch = Exists(dir + "/batch.json"), has_results = Exists(dir + "/results.jsonl");
  if (!has_batch && !has_results)
    throw BadInput(dir + ": not a batch directory (neither batch.json nor results.jsonl)");
  int lo = 0, hi = 0;
  if (has_batch) {
    d.batch = LoadJsonFile(dir + "/batch.json");
    if (d.batch.value("format", std::string()) != kBatchFormat)
      throw BadInput(dir + "/batch.json: not a " + std::string(kBatchFormat) + " file");
    if (d.batch.contains("objects") && d.batch["objects"].is_array() && d.batch["objects"].size() == 2) {
      lo = d.batch["objects"][0].get<int>();
      hi = d.batch["objects"][1].get<int>();
    }
    if (d.batch.contains("parts") && d.batch["parts"].is_array()) {
      for (const auto& p : d.batch["parts"]) {
        const std::uint64_t seed = p.value("seed", std::uint64_t{0});
        const int count = p.value("count", 0), shard = p.value("shard", 0), shards = std::max(1, p.value("shards", 1));
        for (int i = 0; i < count; ++i)
          if (i % shards == shard) d.expected.insert(seed + static_cast<std::uint64_t>(i));
      }
    }
  }
  d.lines = ReadResultsLines(dir + "/results.jsonl", /*tolerate_torn_tail=*/true);
  // Episodes started but without a line: their batch was killed while they ran.
  std::set<std::uint64_t> seen;
  for (const auto& line : d.lines) seen.insert(line.value("seed", std::uint64_t{0}));
  std::vector<std::uint64_t> started;
  if (DIR* episodes = opendir((dir + "/episodes").c_str())) {
    while (dirent* e = readdir(episodes)) {
      const std::string name = e->d_name;
      if (name.rfind("seed_", 0) != 0 || name.size() == 5) continue;
      if (name.find_first_not_of("0123456789", 5) != std::string::npos) continue;  // seed_S.prev_K: an earlier attempt
      started.push_back(std::stoull(name.substr(5)));
    }
    closedir(episodes);
  }
  std::sort(started.begin(), started.end());
  for (const std::uint64_t seed : started) {
    if (seen.count(seed)) continue;
    nlohmann::json line = {{"seed", seed},
                           {"outcome", "interrupted"},
                           {"scanned", true},
                           {"dir", "episodes/seed_" + std::to_string(seed)},
                           {"objects", hi > 0 ? ObjectsForSeed(seed, lo, hi) : 0}};
    if (d.batch.is_object() && d.batch.contains("config_hash")) line["config_hash"] = d.batch["config_hash"];
    const std::string record = dir + "/episodes/seed_" + std::to_string(seed) + "/episode.json";
    if (Exists(record)) {
      try {
        const nlohmann::json j = LoadJsonFile(record);
        if (j.contains("metrics") && j["metrics"].is_object()) line["metrics"] = j["metrics"];
        // A batch of scene files has no object range: the record's scene says how many there were.
        if (hi == 0 && j.contains("scene") && j["scene"].is_object() && j["scene"].contains("objects") &&
            j["scene"]["objects"].is_array())
          line["objects"] = j["scene"]["objects"].size();
        AddRecordFingerprints(j, &line);
      } catch (const BadInput&) {
        // An unreadable record: the batch's object count stands.
      }
    }
    d.lines.push_back(line);
  }
  std::stable_sort(d.lines.begin(), d.lines.end(), [](const nlohmann::json& x, const nlohmann::json& y) {
    return x.value("seed", std::uint64_t{0}) < y.value("seed", std::uint64_t{0});
  });
  return d;
}

void CheckNoDuplicates(const std::vector<BatchDir>& dirs) {
  std::map<std::uint64_t, std::string> where;
  std::vector<std::string> dups;
  for (const auto& d : dirs) {
    for (const auto& line : d.lines) {
      const std::uint64_t seed = line.value("seed", std::uint64_t{0});
      auto [it, inserted] = where.emplace(seed, d.dir);
      if (!inserted) dups.push_back("seed " + std::to_string(seed) + " in " + it->second + " and " + d.dir);
    }
  }
  if (!dups.empty())
    throw BadInput("declutter merge: duplicate seeds (each episode must be counted once; merge each shard once): " +
                   Join(dups, "; "));
}

MergeResult MergeBatchDirs(const std::vector<BatchDir>& dirs) {
  MergeResult r;
  // The same configuration everywhere: batch.json's hash, then the episodes' own effective configs.
  const BatchDir* first_with_batch = nullptr;
  for (const auto& d : dirs) {
    if (!d.batch.is_object()) {
      r.notes.push_back(d.dir + " has no batch.json (an older batch): its configuration is checked only through its "
                                "episodes' records");
      continue;
    }
    if (!first_with_batch) {
      first_with_batch = &d;
      continue;
    }
    if (d.batch.value("config_hash", std::string()) != first_with_batch->batch.value("config_hash", std::string())) {
      const auto diffs = ConfigDifferences(first_with_batch->batch.value("config", nlohmann::json()),
                                           d.batch.value("config", nlohmann::json()));
      throw BadInput("declutter merge: " + first_with_batch->dir + " and " + d.dir +
                     " were run with different configurations (config hash " +
                     first_with_batch->batch.value("config_hash", std::string("?")) + " | " +
                     d.batch.value("config_hash", std::string("?")) + "): " + Join(diffs, "; ") +
                     ". Merge only shards of one batch (compare arms with `merge --compare A B`).");
    }
  }
  std::map<std::string, std::string> effective;  // hash -> "DIR seed S"
  for (const auto& d : dirs)
    for (const auto& line : d.lines)
      if (line.contains("effective_config_hash"))
        effective.emplace(line["effective_config_hash"].get<std::string>(),
                          d.dir + " (seed " + std::to_string(line.value("seed", std::uint64_t{0})) + ")");
  if (effective.size() > 1) {
    std::vector<std::string> items;
    for (const auto& [hash, where] : effective) items.push_back(hash + " in " + where);
    throw BadInput("declutter merge: the episodes' effective executor/sensor configurations differ: " + Join(items, "; ") +
                   ". Merge only shards of one batch.");
  }
  CheckNoDuplicates(dirs);

  std::set<std::string> builds;
  nlohmann::json parts = nlohmann::json::array();
  for (const auto& d : dirs) {
    if (d.batch.is_object()) {
      if (d.batch.contains("build_revision")) builds.insert(d.batch["build_revision"].get<std::string>());
      for (auto p : d.batch.value("parts", nlohmann::json::array())) {
        p["dir"] = p.contains("dir") ? d.dir + "/" + p["dir"].get<std::string>() : d.dir;
        parts.push_back(p);
      }
    }
    std::set<std::uint64_t> have;
    std::map<std::uint64_t, bool> interrupted;
    for (auto line : d.lines) {
      const std::uint64_t seed = line.value("seed", std::uint64_t{0});
      if (line.value("outcome", std::string()) == "interrupted") {
        interrupted[seed] = true;
      } else {
        have.insert(seed);
      }
      const std::string rel = line.value("dir", std::string());
      if (!rel.empty() && rel[0] != '/' && Exists(d.dir + "/" + rel)) line["dir"] = d.dir + "/" + rel;
      r.lines.push_back(line);
    }
    std::vector<std::string> lacking;
    for (const std::uint64_t seed : d.expected) {
      if (have.count(seed)) continue;
      r.missing_seeds.push_back(seed);
      lacking.push_back(std::to_string(seed) + (interrupted.count(seed) ? " (interrupted)" : " (not started)"));
    }
    if (!lacking.empty()) {
      std::string what;
      for (const auto& p : d.batch.value("parts", nlohmann::json::array())) what += (what.empty() ? "" : ", ") + PartText(p);
      r.missing.push_back("missing: " + d.dir + " (" + what + "): " + std::to_string(lacking.size()) + " of " +
                          std::to_string(d.expected.size()) + " episodes have no result: seeds " +
                          Join(lacking, ", ", 50) + " (run the batch / resubmit the array task again to complete them)");
    }
  }
  if (builds.size() > 1) {
    std::vector<std::string> b(builds.begin(), builds.end());
    r.notes.push_back("the directories were run with different builds: " + Join(b, ", "));
  }
  std::stable_sort(r.lines.begin(), r.lines.end(), [](const nlohmann::json& x, const nlohmann::json& y) {
    return x.value("seed", std::uint64_t{0}) < y.value("seed", std::uint64_t{0});
  });
  std::sort(r.missing_seeds.begin(), r.missing_seeds.end());
  r.batch = {{"format", kBatchFormat}, {"parts", parts}, {"merged_from", nlohmann::json::array()}};
  for (const auto& d : dirs) r.batch["merged_from"].push_back(d.dir);
  if (first_with_batch) {
    for (const char* key : {"config", "config_hash", "objects", "run_options"})
      if (first_with_batch->batch.contains(key)) r.batch[key] = first_with_batch->batch[key];
  }
  if (builds.size() == 1) r.batch["build_revision"] = *builds.begin();
  return r;
}

namespace {

using TallyBySeed = std::map<std::uint64_t, EpisodeTally>;

// The table of paired differences B - A per seed (objects removed, removable removed, actions,
// disturbances per scene) with their bootstrap intervals (row k seeded kBootstrapSeed + k); returns
// what each interval supports, one sentence per row.
std::vector<std::string> AppendPairedDifferences(TallyBySeed& ta, TallyBySeed& tb, const std::vector<std::uint64_t>& paired,
                                                 std::ostringstream* os) {
  char buf[512];
  struct Metric {
    const char* name;
    double (*get)(const EpisodeTally&);
  };
  const Metric metrics[] = {
      {"objects removed per scene", [](const EpisodeTally& t) { return double(t.removed); }},
      {"removable objects removed per scene", [](const EpisodeTally& t) { return double(t.removed_removable); }},
      {"actions per scene", [](const EpisodeTally& t) { return double(t.actions); }},
      {"disturbances per scene", [](const EpisodeTally& t) { return double(t.disturbances); }},
  };
  std::snprintf(buf, sizeof buf, "  %-38s %9s %9s %9s   %s\n", "per paired seed (mean)", "A", "B", "B - A",
                "95% interval of B - A (bootstrap over paired seeds)");
  *os << buf;
  std::uint64_t offset = 0;
  std::vector<std::string> verdicts;
  for (const auto& m : metrics) {
    std::vector<double> diffs_v;
    double sa = 0, sb = 0;
    for (const auto seed : paired) {
      sa += m.get(ta[seed]);
      sb += m.get(tb[seed]);
      diffs_v.push_back(m.get(tb[seed]) - m.get(ta[seed]));
    }
    const double n = static_cast<double>(paired.size());
    const Interval ci = BootstrapRatio(diffs_v, {}, kBootstrapResamples, kBootstrapSeed + offset++);
    std::snprintf(buf, sizeof buf, "  %-38s %9.3f %9.3f %+9.3f   [%+.3f, %+.3f]\n", m.name, sa / n, sb / n, (sb - sa) / n,
                  ci.lo, ci.hi);
    *os << buf;
    std::string verdict;
    if (ci.valid && ci.lo > 0) {
      verdict = std::string("B has more ") + m.name + " than A (the interval lies above 0)";
    } else if (ci.valid && ci.hi < 0) {
      verdict = std::string("B has fewer ") + m.name + " than A (the interval lies below 0)";
    } else {
      verdict = std::string(m.name) + ": no difference shown on these seeds (the interval includes 0)";
    }
    verdicts.push_back(verdict);
  }
  return verdicts;
}

// The arms' rates over the paired seeds, with their Wilson intervals.
void AppendArmRates(const TallyBySeed& ta, const TallyBySeed& tb, const std::vector<std::uint64_t>& paired,
                    std::ostringstream* os) {
  char buf[512];
  for (const auto* arm : {&ta, &tb}) {
    double removed = 0, objects = 0, rr = 0, removable = 0;
    for (const auto seed : paired) {
      const EpisodeTally& t = arm->at(seed);
      removed += t.removed;
      objects += t.objects;
      rr += t.removed_removable;
      removable += t.removable;
    }
    const Interval w = WilsonInterval(removed, objects), wr = WilsonInterval(rr, removable);
    std::snprintf(buf, sizeof buf,
                  "  %s: removed %.1f %% of all objects [%.1f, %.1f] (%d of %d), %.1f %% of removable ones [%.1f, %.1f] "
                  "(Wilson)\n",
                  arm == &ta ? "A" : "B", objects > 0 ? 100 * removed / objects : 0.0, 100 * w.lo, 100 * w.hi,
                  static_cast<int>(removed), static_cast<int>(objects), removable > 0 ? 100 * rr / removable : 0.0,
                  100 * wr.lo, 100 * wr.hi);
    *os << buf;
  }
}

}  // namespace

std::string FormatComparison(const BatchDir& a, const BatchDir& b) {
  std::map<std::uint64_t, EpisodeTally> ta, tb;
  std::map<std::uint64_t, std::string> scene_a, scene_b;
  for (const auto& line : a.lines) {
    const EpisodeTally t = TallyLine(line);
    ta[t.seed] = t;
    scene_a[t.seed] = line.value("scene_hash", std::string());
  }
  for (const auto& line : b.lines) {
    const EpisodeTally t = TallyLine(line);
    tb[t.seed] = t;
    scene_b[t.seed] = line.value("scene_hash", std::string());
  }
  std::vector<std::uint64_t> paired;
  std::vector<std::string> only_a, only_b;
  for (const auto& [seed, t] : ta) (tb.count(seed) ? paired.push_back(seed) : only_a.push_back(std::to_string(seed)));
  for (const auto& [seed, t] : tb)
    if (!ta.count(seed)) only_b.push_back(std::to_string(seed));
  std::ostringstream os;
  os << "paired comparison: A = " << a.dir << ", B = " << b.dir << "\n";
  const nlohmann::json ca = a.batch.is_object() ? a.batch.value("config", nlohmann::json()) : nlohmann::json();
  const nlohmann::json cb = b.batch.is_object() ? b.batch.value("config", nlohmann::json()) : nlohmann::json();
  const auto diffs = ConfigDifferences(ca, cb);
  os << "  configurations (A | B): " << (diffs.empty() ? std::string("the same") : Join(diffs, "; ")) << "\n";
  os << "  paired seeds: " << paired.size() << "\n";
  if (!only_a.empty()) os << "  only in A (left out): seeds " << Join(only_a, ", ", 50) << "\n";
  if (!only_b.empty()) os << "  only in B (left out): seeds " << Join(only_b, ", ", 50) << "\n";
  int scenes_differ = 0, failed_a = 0, failed_b = 0;
  for (const auto seed : paired) {
    if (!scene_a[seed].empty() && !scene_b[seed].empty() && scene_a[seed] != scene_b[seed]) ++scenes_differ;
    if (!ta[seed].finished) ++failed_a;
    if (!tb[seed].finished) ++failed_b;
  }
  if (scenes_differ > 0)
    os << "  note: " << scenes_differ
       << " paired seed(s) have different scenes in the two arms (their generator options differ): the pairs share a "
          "seed, not a scene\n";
  if (failed_a + failed_b > 0)
    os << "  unfinished episodes (counted with nothing removed): A " << failed_a << ", B " << failed_b << "\n";
  if (paired.empty()) {
    os << "  no seed is in both arms: nothing to compare\n";
    return os.str();
  }
  const std::vector<std::string> verdicts = AppendPairedDifferences(ta, tb, paired, &os);
  AppendArmRates(ta, tb, paired, &os);
  os << "  what the intervals support:\n";
  for (const auto& v : verdicts) os << "    - " << v << "\n";
  os << "  (paired difference B - A per seed; percentile bootstrap over the paired seeds, " << kBootstrapResamples
     << " resamples, seed " << kBootstrapSeed << " + row)\n";
  return os.str();
}

}  // namespace declutter::tools
