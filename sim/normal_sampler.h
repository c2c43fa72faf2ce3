#pragma once
/// @file
/// Fast standard-normal draws from a `declutter::Rng`, for the per-pixel sensor noise (three draws per
/// pixel of a 640 x 480 frame must cost a few milliseconds, which Box-Muller's log, sqrt and cos do not).
///
/// The ziggurat method of G. Marsaglia and W. W. Tsang, "The Ziggurat Method for Generating Random
/// Variables", J. Statistical Software 5(8), 2000: the half-normal density f(x) = exp(-x^2/2) is
/// covered by 128 stacked layers of equal area V (the bottom one includes the tail beyond r); a draw
/// picks a layer and a point in it, and accepts at once when the point lies under the curve for every
/// height of its layer (about 98.8% of draws). One `Rng::Uniform01` call (53 bits: 7 for the layer, 1 for
/// the sign, 45 for the abscissa) per accepted draw. Deterministic: the same Rng state gives the same
/// values on every platform that has the same libm `exp` and `log` in the rare rejection branches.

#include <array>
#include <cstdint>
#include <limits>

#include "common/rng.h"

namespace declutter::sim {

/// Draws N(0, 1) values from an Rng by the ziggurat method. The tables are built once, in the
/// constructor; drawing is const and thread-compatible (the Rng carries all state).
class NormalSampler {
 public:
  NormalSampler();
  /// One standard normal draw.
  double operator()(Rng* rng) const;
  /// One standard normal draw whose common path (98.8%) uses the 27 random bits given (7 layer, 1 sign,
  /// 19 abscissa: a resolution of 2e-6 of the layer width) instead of a fresh Rng draw, so one Rng
  /// draw can serve several per-pixel decisions; the rare slow path draws from `rng`.
  double FromBits(std::uint32_t bits27, Rng* rng) const;

 private:
  static constexpr int kLayers = 128;
  /// x for layer `layer` and uniform `u` in [0, 1).
  double Abscissa(unsigned layer, double u) const { return u * (layer == 0 ? base_width_ : x_[layer - 1]); }
  /// The accepted value if (layer, u) falls in the layer's part under the curve, else NaN.
  double Try(unsigned layer, bool negative, double u) const {
    const double x = Abscissa(layer, u);
    if (x < x_[layer == 0 ? 0 : layer]) return negative ? -x : x;
    return std::numeric_limits<double>::quiet_NaN();
  }
  double Slow(Rng* rng, int layer, double x, bool negative) const;
  std::array<double, kLayers> x_{};  ///< layer edges, decreasing: x_[0] = r, x_[127] = 0 (the top)
  std::array<double, kLayers> f_{};  ///< f(x_[i]), increasing to f_[127] = 1
  double base_width_ = 0;                ///< V / f(r): width of the bottom layer's rectangle incl. tail
};

}  // namespace declutter::sim
