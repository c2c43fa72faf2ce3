#pragma once
/// @file
/// Summary statistics for benchmarks and episode metrics.

#include <algorithm>
#include <cmath>
#include <vector>

namespace declutter {

/// Median, spread and extremes of a sample.
struct Summary {
  std::size_t count = 0;
  double mean = 0, median = 0, p10 = 0, p90 = 0, min = 0, max = 0, stddev = 0;
};

/// Linear-interpolated quantile q in [0, 1] of a sorted, non-empty sample.
inline double SortedQuantile(const std::vector<double>& sorted, double q) {
  if (sorted.size() == 1) return sorted[0];
  const double pos = q * (sorted.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - i;
  return i + 1 < sorted.size() ? sorted[i] * (1 - f) + sorted[i + 1] * f : sorted[i];
}

/// Summarises `values` (an empty sample gives all zeros).
inline Summary Summarize(std::vector<double> values) {
  Summary s;
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / values.size();
  double ss = 0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.stddev = values.size() > 1 ? std::sqrt(ss / (values.size() - 1)) : 0.0;
  s.median = SortedQuantile(values, 0.5);
  s.p10 = SortedQuantile(values, 0.1);
  s.p90 = SortedQuantile(values, 0.9);
  s.min = values.front();
  s.max = values.back();
  return s;
}

}  // namespace declutter
