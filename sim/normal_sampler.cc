#include "sim/normal_sampler.h"

#include <cmath>
#include <cstdint>

namespace declutter::sim {

namespace {
// Marsaglia & Tsang (2000), 128 layers: the bottom layer's right edge r and the common layer area V
// of f(x) = exp(-x^2 / 2).
constexpr double kR = 3.442619855899;
constexpr double kV = 9.91256303526217e-3;
constexpr double k2Pow53 = 9007199254740992.0;
constexpr double k2PowMinus45 = 1.0 / 35184372088832.0;
constexpr int kMaxAttempts = 64;  // a rejection has probability ~0.012: 64 in a row never happens
}  // namespace

NormalSampler::NormalSampler() {
  // Layer 0 is the base: heights [0, f(r)] plus the tail, area V = r f(r) + the tail's area. Layer
  // j >= 1 is the rectangle of width x_[j - 1] over heights [f_[j - 1], f_[j]], area V; the top one ends
  // at f = 1 (x = 0).
  x_[0] = kR;
  f_[0] = std::exp(-0.5 * kR * kR);
  for (int i = 0; i + 2 < kLayers; ++i) {
    f_[i + 1] = f_[i] + kV / x_[i];
    x_[i + 1] = std::sqrt(-2.0 * std::log(f_[i + 1]));
  }
  x_[kLayers - 1] = 0.0;
  f_[kLayers - 1] = 1.0;
  base_width_ = kV / f_[0];
}

double NormalSampler::operator()(Rng* rng) const {
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    const auto bits = static_cast<std::uint64_t>(rng->Uniform01() * k2Pow53);  // the draw's 53 bits
    const double fast = Try(bits & 0x7F, (bits >> 7) & 1u, static_cast<double>(bits >> 8) * k2PowMinus45);
    if (!std::isnan(fast)) return fast;
    const double slow = Slow(rng, static_cast<int>(bits & 0x7F), Abscissa(bits & 0x7F, static_cast<double>(bits >> 8) * k2PowMinus45), (bits >> 7) & 1u);
    if (!std::isnan(slow)) return slow;
  }
  return rng->Normal(0.0, 1.0);
}

double NormalSampler::FromBits(std::uint32_t bits27, Rng* rng) const {
  const unsigned layer = bits27 & 0x7F;
  const bool negative = (bits27 >> 7) & 1u;
  const double u = static_cast<double>(bits27 >> 8) * (1.0 / 524288.0);  // 19 bits: uniform in [0, 1)
  const double fast = Try(layer, negative, u);
  if (!std::isnan(fast)) return fast;
  const double slow = Slow(rng, static_cast<int>(layer), Abscissa(layer, u), negative);
  return std::isnan(slow) ? (*this)(rng) : slow;
}

double NormalSampler::Slow(Rng* rng, int layer, double x, bool negative) const {
  if (layer == 0) {
    // The tail beyond r (Marsaglia 1964): r + a with a ~ Exp(r) accepted with probability exp(-a^2/2).
    for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
      const double a = -std::log(1.0 - rng->Uniform01()) / kR;
      const double b = -std::log(1.0 - rng->Uniform01());
      if (b + b >= a * a) return negative ? -(kR + a) : kR + a;
    }
    return std::nan("");
  }
  // The wedge: accept if a uniform height in the layer lies under the curve.
  const double y = f_[layer - 1] + rng->Uniform01() * (f_[layer] - f_[layer - 1]);
  if (y < std::exp(-0.5 * x * x)) return negative ? -x : x;
  return std::nan("");
}

}  // namespace declutter::sim
