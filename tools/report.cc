#include "tools/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "common/rng.h"
#include "tools/batch_summary.h"

namespace declutter::tools {
namespace fs = std::filesystem;
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// One episode of a batch: its results line and, where found, its directory and record.
struct Entry {
  std::string name;                           // page name (unique within the report)
  std::string dir;                            // the episode directory, "" if not found
  nlohmann::json line = nlohmann::json::object();  // the results.jsonl line (or one made from the record)
  nlohmann::json record;                      // episode.json, null if missing or unreadable
  std::string problem;                        // why the record is missing
};

struct Batch {
  std::string dir, name;
  bool single = false;  // an episode directory rather than a batch
  std::vector<Entry> entries;
  nlohmann::json summary_file;  // summary.json when present
};

std::string Esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string Fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "&ndash;";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string BaseName(const std::string& p) {
  std::string s = p;
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return fs::path(s).filename().string();
}

nlohmann::json Metrics(const Entry& e) {
  if (e.line.contains("metrics") && e.line["metrics"].is_object()) return e.line["metrics"];
  if (e.record.is_object() && e.record.contains("metrics")) return e.record["metrics"];
  return nlohmann::json::object();
}
std::string Outcome(const Entry& e) {
  if (e.line.contains("outcome")) return e.line.value("outcome", std::string("unknown"));
  if (e.record.is_object()) return e.record.value("outcome", std::string("unknown"));
  return "unknown";
}
double Num(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
}

void LoadRecord(Entry* e) {
  if (e->dir.empty()) return;
  try {
    e->record = LoadJsonFile(e->dir + "/episode.json");
  } catch (const BadInput& ex) {
    e->record = nullptr;
    e->problem = ex.what();
  }
}

Batch LoadBatch(const std::string& dir) {
  Batch b;
  b.dir = dir;
  b.name = BaseName(dir);
  if (fs::exists(dir + "/episode.json")) {
    b.single = true;
    Entry e;
    e.name = b.name.empty() ? "episode" : b.name;
    e.dir = dir;
    LoadRecord(&e);
    if (e.record.is_null()) throw BadInput(e.problem);  // names the file (and the line and column)
    e.line = {{"outcome", e.record.value("outcome", std::string("unknown"))},
              {"metrics", e.record.value("metrics", nlohmann::json::object())},
              {"dir", dir}};
    if (e.record.contains("header") && e.record["header"].contains("seed")) e.line["seed"] = e.record["header"]["seed"];
    else if (e.record.contains("seed")) e.line["seed"] = e.record["seed"];
    b.entries.push_back(std::move(e));
    return b;
  }
  const std::string results = dir + "/results.jsonl";
  if (!fs::exists(results))
    throw BadInput("declutter report: " + dir + ": neither an episode directory (episode.json) nor a batch directory "
                   "(results.jsonl)");
  std::ifstream in(results);
  std::string text;
  int number = 0;
  std::set<std::string> names;
  while (std::getline(in, text)) {
    ++number;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    Entry e;
    e.line = ParseJson(text, results + ":" + std::to_string(number));
    const std::string recorded = e.line.value("dir", std::string());
    // The recorded directory as written by the batch (relative to where it ran), else inside this
    // batch directory (a batch or shard moved, or merged shards next to each other).
    for (const std::string& candidate : {recorded, dir + "/" + recorded, dir + "/episodes/" + BaseName(recorded),
                                         fs::path(dir).parent_path().string() + "/" + recorded}) {
      if (!recorded.empty() && fs::exists(candidate + "/episode.json")) {
        e.dir = candidate;
        break;
      }
    }
    std::string name = recorded.empty() ? "episode_" + std::to_string(number) : BaseName(recorded);
    if (names.count(name)) name += "_" + std::to_string(number);
    names.insert(name);
    e.name = name;
    if (e.dir.empty()) e.problem = "no episode.json found for '" + recorded + "'";
    LoadRecord(&e);
    b.entries.push_back(std::move(e));
  }
  if (fs::exists(dir + "/summary.json")) {
    try {
      b.summary_file = LoadJsonFile(dir + "/summary.json");
    } catch (const BadInput& ex) {
      std::fprintf(stderr, "declutter report: note: %s (summary.json left out)\n", ex.what());
    }
  }
  return b;
}

// Hard-links (or copies) `from` to `to`; false if `from` does not exist.
bool Publish(const std::string& from, const std::string& to) {
  std::error_code ec;
  if (!fs::exists(from, ec)) return false;
  fs::remove(to, ec);
  fs::create_hard_link(from, to, ec);
  if (ec) {
    ec.clear();
    fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
    if (ec) throw Error("declutter report: cannot copy " + from + " to " + to + ": " + ec.message());
  }
  return true;
}

const char* kStyle = R"(<style>
body{font-family:"DejaVu Sans",sans-serif;margin:24px auto;max-width:1100px;color:#1a1a1a;line-height:1.4}
h1{font-size:22px;margin:0 0 4px} h2{font-size:18px;margin:28px 0 8px;border-bottom:1px solid #ddd}
h3{font-size:15px;margin:18px 0 6px} .muted{color:#666;font-size:13px}
table{border-collapse:collapse;font-size:13px} td,th{border:1px solid #ddd;padding:3px 8px;text-align:left}
th{background:#f3f3f5} th.sortable{cursor:pointer} th.sortable:after{content:" \2195";color:#999}
td.num{text-align:right;font-variant-numeric:tabular-nums}
.cleared{color:#1e8c3c;font-weight:bold} .failed{color:#c81e1e;font-weight:bold}
.plots{display:flex;flex-wrap:wrap;gap:18px} figure{margin:0} figcaption{font-size:12px;color:#666}
img.sheet{max-width:100%;border:1px solid #ddd} video{max-width:100%;background:#000}
details{margin:4px 0} summary{cursor:pointer}
</style>)";

const char* kSortScript = R"(<script>
// Sorts the episode table by the clicked column (numbers numerically), again to reverse.
document.querySelectorAll('table.sortable-table').forEach(function(table){
  table.querySelectorAll('th.sortable').forEach(function(th, col){
    th.addEventListener('click', function(){
      var body = table.tBodies[0], rows = Array.prototype.slice.call(body.rows);
      var dir = th.dataset.dir === 'asc' ? -1 : 1; th.dataset.dir = dir === 1 ? 'asc' : 'desc';
      rows.sort(function(a, b){
        var x = a.cells[col].dataset.v !== undefined ? a.cells[col].dataset.v : a.cells[col].textContent;
        var y = b.cells[col].dataset.v !== undefined ? b.cells[col].dataset.v : b.cells[col].textContent;
        var nx = parseFloat(x), ny = parseFloat(y);
        if (!isNaN(nx) && !isNaN(ny)) return dir * (nx - ny);
        return dir * String(x).localeCompare(String(y));
      });
      rows.forEach(function(r){ body.appendChild(r); });
    });
  });
});
</script>)";

std::string Page(const std::string& title, const std::string& body, bool script) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + Esc(title) + "</title>" + kStyle +
         "</head><body>\n" + body + (script ? kSortScript : "") + "\n</body></html>\n";
}

// Scatter of removed fraction against object count, one dot per episode, the mean per count as a line.
std::string SvgRemovalPlot(const std::vector<std::pair<int, double>>& points, int width = 520) {
  const int height = 260, left = 46, right = 12, top = 26, bottom = 36;
  int lo = 1000, hi = 0;
  for (const auto& p : points) lo = std::min(lo, p.first), hi = std::max(hi, p.first);
  if (points.empty()) lo = 0, hi = 1;
  if (hi == lo) --lo, ++hi;
  const double pw = width - left - right, ph = height - top - bottom;
  // Half a count of room on either side, so the dots of the smallest and largest counts stay inside.
  auto X = [&](double n) { return left + (n - lo + 0.5) / (hi - lo + 1.0) * pw; };
  auto Y = [&](double f) { return top + (1 - f) * ph; };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"11\">";
  s << "<text x=\"" << left << "\" y=\"16\" font-size=\"13\" font-weight=\"bold\">objects removed against objects at start</text>";
  for (int k = 0; k <= 4; ++k) {
    const double f = k / 4.0;
    s << "<line x1=\"" << left << "\" x2=\"" << width - right << "\" y1=\"" << Y(f) << "\" y2=\"" << Y(f)
      << "\" stroke=\"#e4e4e4\"/><text x=\"" << left - 4 << "\" y=\"" << Y(f) + 4 << "\" text-anchor=\"end\">"
      << static_cast<int>(100 * f) << "%</text>";
  }
  for (int n = lo; n <= hi; ++n)
    s << "<text x=\"" << X(n) << "\" y=\"" << height - bottom + 14 << "\" text-anchor=\"middle\">" << n << "</text>";
  s << "<text x=\"" << left + pw / 2 << "\" y=\"" << height - 6 << "\" text-anchor=\"middle\">objects at start</text>";
  std::map<int, std::pair<double, int>> mean;
  int i = 0;
  for (const auto& p : points) {
    const double jitter = ((i++ * 37) % 11 - 5) * 0.04 * pw / (hi - lo + 1.0);
    s << "<circle cx=\"" << X(p.first) + jitter << "\" cy=\"" << Y(p.second) << "\" r=\"3\" fill=\"#1f77b4\" fill-opacity=\"0.55\"/>";
    mean[p.first].first += p.second;
    mean[p.first].second += 1;
  }
  std::string path;
  for (const auto& [n, m] : mean) {
    char b[64];
    std::snprintf(b, sizeof b, "%s%.1f,%.1f", path.empty() ? "M" : " L", X(n), Y(m.first / m.second));
    path += b;
  }
  if (!path.empty()) s << "<path d=\"" << path << "\" fill=\"none\" stroke=\"#ff7f0e\" stroke-width=\"2\"/>";
  s << "<text x=\"" << width - right << "\" y=\"16\" text-anchor=\"end\" fill=\"#ff7f0e\">mean per count</text></svg>";
  return s.str();
}

// Paired comparison: removed fraction of the same seed in batch A (x) and B (y).
std::string SvgPairedPlot(const std::vector<std::pair<double, double>>& pairs, const std::string& a, const std::string& b) {
  const int size = 300, m = 44;
  const double p = size - 2 * m + 10;
  auto X = [&](double f) { return m + f * p; };
  auto Y = [&](double f) { return m - 10 + (1 - f) * p; };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size + 40 << "\" height=\"" << size + 20
    << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"11\">";
  s << "<text x=\"" << m << "\" y=\"16\" font-size=\"13\" font-weight=\"bold\">removed per seed: " << Esc(a) << " vs "
    << Esc(b) << "</text>";
  s << "<rect x=\"" << X(0) << "\" y=\"" << Y(1) << "\" width=\"" << p << "\" height=\"" << p
    << "\" fill=\"none\" stroke=\"#ccc\"/><line x1=\"" << X(0) << "\" y1=\"" << Y(0) << "\" x2=\"" << X(1) << "\" y2=\""
    << Y(1) << "\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>";
  for (int k = 0; k <= 2; ++k) {
    const double f = k / 2.0;
    s << "<text x=\"" << X(f) << "\" y=\"" << Y(0) + 14 << "\" text-anchor=\"middle\">" << 50 * k << "%</text>";
    s << "<text x=\"" << X(0) - 4 << "\" y=\"" << Y(f) + 4 << "\" text-anchor=\"end\">" << 50 * k << "%</text>";
  }
  s << "<text x=\"" << X(0.5) << "\" y=\"" << Y(0) + 28 << "\" text-anchor=\"middle\">" << Esc(a) << "</text>";
  s << "<text x=\"12\" y=\"" << Y(0.5) << "\" transform=\"rotate(-90 12 " << Y(0.5) << ")\" text-anchor=\"middle\">"
    << Esc(b) << "</text>";
  for (const auto& [x, y] : pairs)
    s << "<circle cx=\"" << X(x) << "\" cy=\"" << Y(y) << "\" r=\"3.5\" fill=\"#9467bd\" fill-opacity=\"0.6\"/>";
  s << "</svg>";
  return s.str();
}

std::string IntervalText(const std::vector<double>& ci, double scale, const char* f) {
  if (ci.size() != 3 || !std::isfinite(ci[0])) return "&ndash;";
  return Fmt(f, scale * ci[0]) + " <span class=\"muted\">[" + Fmt(f, scale * ci[1]) + ", " + Fmt(f, scale * ci[2]) +
         "]</span>";
}

// The rows of summary.json as written by `declutter batch` / `merge`, generically: numbers, strings,
// and objects one level deep (intervals such as {"value", "low", "high"} show as "value [low, high]").
std::string SummaryFileRows(const nlohmann::json& j) {
  std::string rows;
  auto value_text = [](const nlohmann::json& v) -> std::string {
    if (v.is_number_integer()) return std::to_string(v.get<long long>());
    if (v.is_number()) return Fmt("%.4g", v.get<double>());
    if (v.is_string()) return Esc(v.get<std::string>());
    if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
    if (v.is_object()) {
      const char* lows[] = {"low", "lo", "lower", "ci_low", "ci95_low"};
      const char* highs[] = {"high", "hi", "upper", "ci_high", "ci95_high"};
      double lo = kNaN, hi = kNaN;
      for (const char* k : lows)
        if (v.contains(k) && v[k].is_number()) lo = v[k].get<double>();
      for (const char* k : highs)
        if (v.contains(k) && v[k].is_number()) hi = v[k].get<double>();
      std::string main;
      for (const char* k : {"value", "estimate", "mean", "rate", "fraction", "point"})
        if (v.contains(k) && v[k].is_number()) main = Fmt("%.4g", v[k].get<double>());
      if (std::isfinite(lo) && std::isfinite(hi))
        return (main.empty() ? std::string() : main + " ") + "[" + Fmt("%.4g", lo) + ", " + Fmt("%.4g", hi) + "]";
      std::string s;
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (it->is_structured()) continue;
        s += (s.empty() ? "" : ", ") + Esc(it.key()) + " " +
             (it->is_number() ? Fmt("%.4g", it->get<double>()) : Esc(it->dump()));
      }
      return s;
    }
    if (v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number())
      return "[" + Fmt("%.4g", v[0].get<double>()) + ", " + Fmt("%.4g", v[1].get<double>()) + "]";
    return Esc(v.dump().substr(0, 200));
  };
  for (auto it = j.begin(); it != j.end(); ++it)
    rows += "<tr><td>" + Esc(it.key()) + "</td><td>" + value_text(*it) + "</td></tr>";
  return rows;
}

std::string StepsHtml(const nlohmann::json& record) {
  std::ostringstream s;
  if (!record.contains("steps") || !record["steps"].is_array()) return "";
  for (const auto& sj : record["steps"]) {
    const int index = sj.value("index", 0);
    std::string title = sj.contains("action") ? sj["action"].get<std::string>() : (sj.contains("no_plan") ? "no plan" : "no action");
    s << "<section class=\"step\" id=\"step" << index << "\"><h3>step " << index << ": " << Esc(title);
    if (sj.contains("relaxation")) s << " <span class=\"muted\">(relaxed, rung " << sj["relaxation"].value("rung", 0) << ")</span>";
    s << "</h3><p class=\"muted\">";
    for (const char* k : {"sense_s", "segmentation_s", "predicates_s", "planning_s", "motion_s", "execution_s"})
      if (sj.contains(k)) s << Esc(std::string(k).substr(0, std::string(k).size() - 2)) << " " << Fmt("%.2f s", sj.value(k, 0.0)) << " &middot; ";
    if (sj.contains("grasp_succeeded") && sj["grasp_succeeded"].is_boolean())
      s << (sj["grasp_succeeded"].get<bool>() ? "in the bin" : "<b>not in the bin</b>");
    s << "</p>";
    if (sj.contains("plan") && sj["plan"].is_array()) {
      s << "<p>plan (cost " << Fmt("%g", sj.value("plan_cost", kNaN)) << "): ";
      for (const auto& a : sj["plan"]) s << "<code>" << Esc(a.get<std::string>()) << "</code> ";
      s << "</p>";
    }
    if (sj.contains("disturbed") && sj["disturbed"].is_array() && !sj["disturbed"].empty()) {
      s << "<p>disturbed (ground-truth ids): ";
      for (const auto& d : sj["disturbed"])
        s << "#" << d.value("id", -1) << " moved " << Fmt("%.0f mm", 1000 * d.value("moved_m", 0.0))
          << (d.value("toppled", false) ? " (toppled)" : "") << "; ";
      s << "</p>";
    }
    if (sj.contains("rejected") && sj["rejected"].is_array() && !sj["rejected"].empty()) {
      s << "<details><summary>" << sj["rejected"].size() << " actions rejected by the IK check</summary><ul>";
      for (const auto& r : sj["rejected"])
        s << "<li><code>" << Esc(r.value("action", std::string())) << "</code>: " << Esc(r.value("reason", std::string())) << "</li>";
      s << "</ul></details>";
    }
    if (sj.contains("facts") && sj["facts"].is_array()) {
      s << "<details><summary>" << sj["facts"].size() << " facts</summary><table><tr><th>fact</th><th>reason</th></tr>";
      for (const auto& f : sj["facts"])
        s << "<tr><td><code>" << Esc(f.value("fact", std::string())) << "</code></td><td>" << Esc(f.value("reason", std::string()))
          << "</td></tr>";
      s << "</table></details>";
    }
    if (sj.contains("no_plan")) {
      s << "<details open><summary>why no plan</summary><ul>";
      for (const auto& o : sj["no_plan"].value("objects", nlohmann::json::array())) {
        s << "<li><b>" << Esc(o.value("object", std::string())) << "</b>";
        if (o.contains("grasp")) s << ": " << Esc(o["grasp"].get<std::string>());
        if (o.contains("blocked_by"))
          for (const auto& b : o["blocked_by"]) s << " <code>" << Esc(b.get<std::string>()) << "</code>";
        s << "</li>";
      }
      s << "</ul></details>";
    }
    s << "</section>\n";
  }
  return s.str();
}

// The episode's page (`prefix` leads from the page to the report's root) and its assets.
std::string EpisodePage(const Entry& e, const std::string& asset_dir, const std::string& asset_rel,
                        const std::string& back_link) {
  std::ostringstream s;
  const nlohmann::json m = Metrics(e);
  const std::string outcome = Outcome(e);
  s << (back_link.empty() ? "" : "<p><a href=\"" + back_link + "\">&larr; all episodes</a></p>");
  s << "<h1>episode " << Esc(e.name) << ": <span class=\"" << (outcome == "cleared" ? "cleared" : "failed") << "\">"
    << Esc(outcome) << "</span></h1>";
  if (e.record.is_object() && e.record.contains("header")) {
    const auto& h = e.record["header"];
    s << "<p class=\"muted\">" << Esc(h.value("command", std::string())) << " &middot; build "
      << Esc(h.value("build_revision", std::string("?"))) << "</p>";
  }
  s << "<table><tr>";
  for (const char* k : {"objects_start", "removable_start", "removed", "removed_removable", "dropped", "actions", "grasps",
                        "pushes", "disturbances", "relaxed_actions", "wall_time_s"})
    if (m.contains(k)) s << "<th>" << Esc(k) << "</th>";
  s << "</tr><tr>";
  for (const char* k : {"objects_start", "removable_start", "removed", "removed_removable", "dropped", "actions", "grasps",
                        "pushes", "disturbances", "relaxed_actions", "wall_time_s"})
    if (m.contains(k)) s << "<td class=\"num\">" << (m[k].is_number_float() ? Fmt("%.1f", m[k].get<double>()) : Esc(m[k].dump())) << "</td>";
  s << "</tr></table>";
  if (!e.problem.empty()) s << "<p class=\"failed\">" << Esc(e.problem) << "</p>";
  if (!e.dir.empty()) {
    fs::create_directories(asset_dir);
    if (Publish(e.dir + "/episode.mp4", asset_dir + "/episode.mp4"))
      s << "<h2>rollout</h2><video controls preload=\"metadata\" src=\"" << asset_rel << "/episode.mp4\"></video>";
    if (Publish(e.dir + "/contact_sheet.png", asset_dir + "/contact_sheet.png"))
      s << "<h2>contact sheet</h2><img class=\"sheet\" alt=\"contact sheet\" src=\"" << asset_rel << "/contact_sheet.png\">";
    Publish(e.dir + "/episode.json", asset_dir + "/episode.json");
    if (fs::exists(asset_dir + "/episode.json"))
      s << "<p class=\"muted\">record: <a href=\"" << asset_rel << "/episode.json\">episode.json</a></p>";
  }
  if (e.record.is_object()) s << "<h2>steps</h2>" << StepsHtml(e.record);
  return s.str();
}

}  // namespace

std::string SvgBarChart(const std::string& title, const std::vector<std::string>& labels, const std::vector<double>& values,
                        const std::string& unit, int width) {
  const int bar = 18, gap = 6, top = 26, label_w = 150;
  const int height = top + static_cast<int>(labels.size()) * (bar + gap) + 8;
  double vmax = 0;
  for (double v : values)
    if (std::isfinite(v)) vmax = std::max(vmax, v);
  if (!(vmax > 0)) vmax = 1;
  const double pw = width - label_w - 80;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"11\">";
  s << "<text x=\"4\" y=\"16\" font-size=\"13\" font-weight=\"bold\">" << Esc(title) << "</text>";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double y = top + static_cast<double>(i) * (bar + gap);
    const double v = i < values.size() && std::isfinite(values[i]) ? values[i] : 0;
    s << "<text x=\"" << label_w - 6 << "\" y=\"" << y + bar - 5 << "\" text-anchor=\"end\">" << Esc(labels[i]) << "</text>";
    s << "<rect x=\"" << label_w << "\" y=\"" << y << "\" width=\"" << std::max(1.0, v / vmax * pw) << "\" height=\"" << bar
      << "\" fill=\"#1f77b4\"/>";
    s << "<text x=\"" << label_w + v / vmax * pw + 5 << "\" y=\"" << y + bar - 5 << "\">" << Fmt("%.3g", v) << " "
      << Esc(unit) << "</text>";
  }
  s << "</svg>";
  return s.str();
}

std::vector<double> BootstrapRatioInterval(const std::vector<double>& num, const std::vector<double>& den) {
  const std::size_t n = std::min(num.size(), den.size());
  double sn = 0, sd = 0;
  for (std::size_t i = 0; i < n; ++i) sn += num[i], sd += den[i];
  if (n == 0 || !(sd > 0)) return {kNaN, kNaN, kNaN};
  Rng rng(1);
  std::vector<double> stats;
  const int kResamples = 2000;
  stats.reserve(kResamples);
  for (int r = 0; r < kResamples; ++r) {
    double a = 0, b = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(n) - 1));
      a += num[k], b += den[k];
    }
    if (b > 0) stats.push_back(a / b);
  }
  std::sort(stats.begin(), stats.end());
  auto q = [&](double p) { return stats.empty() ? kNaN : stats[static_cast<std::size_t>(std::floor(p * (stats.size() - 1)))]; };
  return {sn / sd, q(0.025), q(0.975)};
}

namespace {

// A batch's per-episode figures for the summary: parallel vectors for the bootstrap intervals.
struct BatchFigures {
  BatchSummary summary;
  std::vector<double> removed, objects, cleared, ones, removable, removed_removable;
  std::vector<std::pair<int, double>> removal_points;  // (objects at the start, fraction removed)
  std::map<std::string, int> outcomes;                 // outcome -> episodes
};

BatchFigures CollectFigures(const Batch& a) {
  BatchFigures f;
  for (const auto& e : a.entries) {
    AddEpisode(e.line, &f.summary);
    const nlohmann::json m = Metrics(e);
    const double n = Num(m, "objects_start"), r = Num(m, "removed");
    if (std::isfinite(n) && std::isfinite(r)) {
      f.removed.push_back(r), f.objects.push_back(n);
      if (n > 0) f.removal_points.push_back({static_cast<int>(n), r / n});
    }
    if (std::isfinite(Num(m, "removable_start")) && std::isfinite(Num(m, "removed_removable")))
      f.removable.push_back(Num(m, "removable_start")), f.removed_removable.push_back(Num(m, "removed_removable"));
    f.cleared.push_back(Outcome(e) == "cleared" ? 1 : 0), f.ones.push_back(1);
  }
  for (const auto& o : f.summary.outcomes) ++f.outcomes[o];
  return f;
}

// The page's heading and summary table (and the batch's own summary.json, folded).
std::string SummarySection(const Batch& a, const std::string& title, const BatchFigures& f) {
  const BatchSummary& summary = f.summary;
  std::ostringstream body;
  body << "<h1>" << Esc(title) << "</h1><p class=\"muted\">" << a.entries.size() << " episodes from " << Esc(a.dir)
       << " &middot; report by declutter " << Esc(BuildRevision()) << "</p>";
  body << "<h2>summary</h2><table id=\"summary\"><tr><th>measure</th><th>value [95% interval, bootstrap over episodes]</th></tr>";
  body << "<tr><td>objects removed</td><td>" << IntervalText(BootstrapRatioInterval(f.removed, f.objects), 100, "%.1f%%")
       << " <span class=\"muted\">(" << summary.removed << " of " << summary.objects << ")</span></td></tr>";
  if (!f.removable.empty())
    body << "<tr><td>removable objects removed</td><td>"
         << IntervalText(BootstrapRatioInterval(f.removed_removable, f.removable), 100, "%.1f%%") << "</td></tr>";
  body << "<tr><td>episodes fully cleared</td><td>" << IntervalText(BootstrapRatioInterval(f.cleared, f.ones), 100, "%.1f%%")
       << " <span class=\"muted\">(" << summary.cleared << " of " << summary.episodes << ")</span></td></tr>";
  body << "<tr><td>actions per object</td><td>" << Fmt("%.2f", summary.objects ? double(summary.actions) / summary.objects : kNaN)
       << " <span class=\"muted\">(" << summary.grasps << " grasps, " << summary.pushes << " pushes)</span></td></tr>";
  body << "<tr><td>disturbances per action</td><td>"
       << Fmt("%.3f", summary.actions ? double(summary.disturbances) / summary.actions : kNaN) << "</td></tr>";
  body << "<tr><td>actions on a relaxed rung</td><td>" << summary.relaxed_actions << "</td></tr>";
  body << "<tr><td>wall time per action</td><td>" << Fmt("%.2f s", summary.actions ? summary.wall_time_s / summary.actions : kNaN)
       << "</td></tr>";
  std::string outcome_text;
  for (const auto& [o, k] : f.outcomes) outcome_text += (outcome_text.empty() ? "" : ", ") + Esc(o) + " " + std::to_string(k);
  body << "<tr><td>outcomes</td><td>" << outcome_text << "</td></tr></table>";
  if (a.summary_file.is_object()) {
    body << "<details><summary>summary.json as written by the batch</summary><table id=\"summary-file\">"
         << SummaryFileRows(a.summary_file) << "</table></details>";
  }
  return body.str();
}

// The paired comparison's figure: per seed in both batches, the fraction of objects removed by a and by b.
std::string PairedFigure(const Batch& a, const Batch& b) {
  std::map<std::string, double> by_seed;
  for (const auto& e : b.entries) {
    const nlohmann::json m = Metrics(e);
    if (e.line.contains("seed") && Num(m, "objects_start") > 0)
      by_seed[e.line["seed"].dump()] = Num(m, "removed") / Num(m, "objects_start");
  }
  std::vector<std::pair<double, double>> pairs;
  std::vector<double> diff, one;
  int better = 0, worse = 0;
  for (const auto& e : a.entries) {
    const nlohmann::json m = Metrics(e);
    if (!e.line.contains("seed") || !(Num(m, "objects_start") > 0)) continue;
    const auto it = by_seed.find(e.line["seed"].dump());
    if (it == by_seed.end()) continue;
    const double fa = Num(m, "removed") / Num(m, "objects_start");
    pairs.push_back({fa, it->second});
    diff.push_back(it->second - fa), one.push_back(1);
    better += it->second > fa + 1e-12, worse += it->second < fa - 1e-12;
  }
  std::ostringstream body;
  body << "<figure>" << SvgPairedPlot(pairs, a.name, b.name) << "<figcaption>" << pairs.size() << " seeds in both; "
       << Esc(b.name) << " removes more in " << better << ", less in " << worse << "; mean difference "
       << IntervalText(BootstrapRatioInterval(diff, one), 100, "%+.1f points") << "</figcaption></figure>";
  return body.str();
}

// The plots: time per action by stage, removal by scene size, outcomes and failures; with a second
// batch, the paired comparison.
std::string PlotsSection(const std::vector<Batch>& batches, const BatchFigures& f) {
  const Batch& a = batches[0];
  const BatchSummary& summary = f.summary;
  std::ostringstream body;
  body << "<h2>plots</h2><div class=\"plots\">";
  std::vector<std::string> labels;
  std::vector<double> values;
  for (const auto& [stage, t] : summary.stage_time_s) {
    labels.push_back(stage);
    values.push_back(summary.actions ? t / summary.actions : kNaN);
  }
  body << "<figure>" << SvgBarChart("time per action, by stage", labels, values, "s") << "</figure>";
  body << "<figure>" << SvgRemovalPlot(f.removal_points) << "</figure>";
  std::vector<std::string> ol;
  std::vector<double> ov;
  for (const auto& [o, k] : f.outcomes) ol.push_back(o), ov.push_back(k);
  ol.push_back("objects left on table");
  int left = 0;
  for (const auto& e : a.entries) left += static_cast<int>(std::max(0.0, Num(Metrics(e), "left_on_table")));
  ov.push_back(left);
  ol.push_back("objects dropped");
  ov.push_back(summary.dropped);
  ol.push_back("failed grasps");
  ov.push_back(summary.failed_grasps);
  body << "<figure>" << SvgBarChart("outcomes and failures", ol, ov, "") << "</figure>";
  if (batches.size() == 2) body << PairedFigure(a, batches[1]);
  body << "</div>";
  return body.str();
}

// The sortable episode table; writes each episode's page under `out`/episodes and counts them (and
// those without a record) in `*result`.
std::string EpisodeTable(const Batch& a, const std::string& out, ReportResult* result) {
  std::ostringstream body;
  body << "<h2>episodes</h2><p class=\"muted\">click a column to sort</p><table id=\"episodes\" class=\"sortable-table\"><thead><tr>";
  for (const char* h : {"episode", "seed", "outcome", "objects", "removed", "actions", "disturbances", "relaxed", "time [s]"})
    body << "<th class=\"sortable\">" << h << "</th>";
  body << "</tr></thead><tbody>\n";
  for (const auto& e : a.entries) {
    const nlohmann::json m = Metrics(e);
    const std::string outcome = Outcome(e);
    const std::string page = "episodes/" + e.name + ".html";
    WriteTextFile(out + "/" + page,
                  Page("episode " + e.name, EpisodePage(e, out + "/episodes/" + e.name, e.name, "../index.html"), false));
    ++result->episodes;
    if (e.dir.empty() || e.record.is_null()) ++result->missing;
    auto num_cell = [&](const char* key, const char* f) {
      const double v = Num(m, key);
      return "<td class=\"num\" data-v=\"" + (std::isfinite(v) ? Fmt("%.6g", v) : std::string("-1")) + "\">" + Fmt(f, v) + "</td>";
    };
    body << "<tr class=\"episode\"><td><a href=\"" << page << "\">" << Esc(e.name) << "</a></td><td class=\"num\">"
         << Esc(e.line.contains("seed") ? e.line["seed"].dump() : std::string()) << "</td><td class=\""
         << (outcome == "cleared" ? "cleared" : "failed") << "\">" << Esc(outcome) << "</td>"
         << num_cell("objects_start", "%.0f") << num_cell("removed", "%.0f") << num_cell("actions", "%.0f")
         << num_cell("disturbances", "%.0f") << num_cell("relaxed_actions", "%.0f") << num_cell("wall_time_s", "%.1f")
         << "</tr>\n";
  }
  body << "</tbody></table>";
  return body.str();
}

}  // namespace

ReportResult WriteReport(const ReportOptions& options) {
  if (options.inputs.empty() || options.inputs.size() > 2)
    throw BadInput("declutter report: expected one directory (or two batches to compare), got " +
                   std::to_string(options.inputs.size()));
  std::vector<Batch> batches;
  for (const auto& in : options.inputs) batches.push_back(LoadBatch(in));
  const Batch& a = batches[0];
  const std::string out = options.out;
  fs::create_directories(out + "/episodes");
  ReportResult result;
  result.index_html = out + "/index.html";
  const std::string title = options.title.empty() ? "declutter report: " + a.name : options.title;

  if (a.single) {
    const Entry& e = a.entries[0];
    WriteTextFile(result.index_html, Page(title, EpisodePage(e, out + "/episodes/" + e.name, "episodes/" + e.name, ""), false));
    result.episodes = 1;
    return result;
  }

  const BatchFigures figures = CollectFigures(a);
  std::string body = SummarySection(a, title, figures);
  body += PlotsSection(batches, figures);
  body += EpisodeTable(a, out, &result);
  WriteTextFile(result.index_html, Page(title, body, true));
  return result;
}

}  // namespace declutter::tools
