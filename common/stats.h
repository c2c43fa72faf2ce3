#pragma once
/// @file
/// Summary statistics for benchmarks and episode metrics.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "common/rng.h"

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

/// A two-sided confidence interval [lo, hi]; `valid` is false where the data cannot give one
/// (no trials, no resample with a non-zero denominator).
struct Interval {
  double lo = 0, hi = 0;
  bool valid = false;
};

/// z of a two-sided 95% normal interval.
constexpr double kZ95 = 1.959963984540054;

/// Wilson score interval of a binomial proportion: `successes` of `trials` (95% for z = kZ95).
/// Unlike the normal approximation it stays inside [0, 1] and is sensible at 0 and at `trials`.
inline Interval WilsonInterval(double successes, double trials, double z = kZ95) {
  Interval ci;
  if (!(trials > 0)) return ci;
  const double p = successes / trials, z2 = z * z;
  const double centre = (p + z2 / (2 * trials)) / (1 + z2 / trials);
  const double half = z / (1 + z2 / trials) * std::sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials));
  ci.lo = std::max(0.0, centre - half);
  ci.hi = std::min(1.0, centre + half);
  ci.valid = true;
  return ci;
}

/// Percentile bootstrap interval (95% by default) of the ratio sum(numerators) / sum(denominators)
/// over units (scenes, paired seeds) resampled with replacement: `resamples` draws from an Rng seeded
/// with `seed`, so the same data and seed give the same interval. A resample whose denominators sum
/// to zero has no ratio and is left out. With `denominators` empty every unit weighs 1 (the mean of
/// `numerators`).
inline Interval BootstrapRatio(const std::vector<double>& numerators, const std::vector<double>& denominators,
                               int resamples, std::uint64_t seed, double level = 0.95) {
  Interval ci;
  const std::size_t n = numerators.size();
  if (n == 0 || resamples <= 0 || (!denominators.empty() && denominators.size() != n)) return ci;
  Rng rng(seed);
  std::vector<double> ratios;
  ratios.reserve(static_cast<std::size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    double num = 0, den = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(n) - 1));
      num += numerators[k];
      den += denominators.empty() ? 1.0 : denominators[k];
    }
    if (den != 0) ratios.push_back(num / den);
  }
  if (ratios.empty()) return ci;
  std::sort(ratios.begin(), ratios.end());
  ci.lo = SortedQuantile(ratios, (1 - level) / 2);
  ci.hi = SortedQuantile(ratios, 1 - (1 - level) / 2);
  ci.valid = true;
  return ci;
}

}  // namespace declutter
