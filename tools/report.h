#pragma once
/// @file
/// `declutter report`: a self-contained static HTML report of an episode directory, a batch directory
/// or merged shards (results.jsonl), optionally against a second batch (paired by seed). Everything
/// it shows is written by declutter: inline SVG plots, a small inline script that sorts the episode
/// table, the episodes' contact sheets and videos copied (hard-linked where possible) next to the
/// pages. Nothing is fetched at view time.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace declutter::tools {

/// What to report on.
struct ReportOptions {
  std::vector<std::string> inputs;  ///< 1 or 2 directories: episode dir(s) or batch dir(s)
  std::string out;                  ///< output directory (index.html and episodes/)
  std::string title;                ///< page title (default: the first input's name)
};

/// What was written.
struct ReportResult {
  std::string index_html;  ///< path of the main page
  int episodes = 0;        ///< episode pages written (first input)
  int missing = 0;         ///< episodes of results.jsonl whose directory or record was not found
};

/// Writes the report. Throws BadInput when an input is neither an episode directory (episode.json)
/// nor a batch directory (results.jsonl), or a file in it is malformed (naming the file and line).
ReportResult WriteReport(const ReportOptions& options);

/// An SVG bar chart (horizontal bars, one per label, value printed at the bar) `width` px wide.
std::string SvgBarChart(const std::string& title, const std::vector<std::string>& labels,
                        const std::vector<double>& values, const std::string& unit, int width = 560);

/// The 95% interval of a ratio of sums over episodes (sum(num) / sum(den)) by a seeded percentile
/// bootstrap over episodes (2000 resamples, seed 1): {estimate, low, high}. Empty input or a zero
/// denominator gives NaNs.
std::vector<double> BootstrapRatioInterval(const std::vector<double>& num, const std::vector<double>& den);

}  // namespace declutter::tools
