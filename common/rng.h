#pragma once
/// @file
/// The one random-number generator type of declutter. Every random choice draws from an explicitly
/// seeded `Rng` owned by its component (scene generator, sensor noise, IK restarts), so the same seed
/// gives the same result. The distributions are written here rather than taken from <random>, whose
/// distributions are implementation-defined: our sequences depend only on std::mt19937_64, which the
/// standard fixes bit for bit.

#include <cmath>
#include <cstdint>
#include <random>

namespace declutter {

/// Seeded pseudo-random generator with portable uniform and normal draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform double in [0, 1) with 53 random bits.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform double in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  /// Uniform integer in [lo, hi] (inclusive); requires lo <= hi.
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    if (span == 0) return static_cast<std::int64_t>(engine_());
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % span;  // rejection sampling, no modulo bias
    std::uint64_t x;
    do {
      x = engine_();
    } while (x >= limit);
    return lo + static_cast<std::int64_t>(x % span);
  }
  /// True with probability p.
  bool Bernoulli(double p) { return Uniform01() < p; }
  /// Normal draw N(mean, stddev^2) by the Box-Muller transform (one draw per call, no cached state).
  double Normal(double mean, double stddev) {
    double u1 = Uniform01();
    while (u1 <= 0.0) u1 = Uniform01();
    const double u2 = Uniform01();
    return mean + stddev * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  /// A 64-bit seed for a child generator (so sub-components get independent, reproducible streams).
  std::uint64_t NextSeed() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace declutter
