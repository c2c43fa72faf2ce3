#include "sim/kinect_noise.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "sim/normal_sampler.h"

namespace declutter::sim {

using perception::CameraIntrinsics;

namespace {

constexpr double kHalfPi = 0.5 * M_PI;
constexpr double kSixtyDegRad = M_PI / 3.0;

/// acos(x) for x in [0, 1] to within 7e-5 rad (Abramowitz & Stegun 4.4.45); libm's acos per pixel
/// would cost a third of the noise model's time budget.
inline double FastAcos01(double x) {
  return std::sqrt(1.0 - x) * (1.5707288 + x * (-0.2121144 + x * (0.0742610 + x * -0.0187293)));
}

inline double AxialSigmaFast(double z, double theta, bool steep) {
  double s = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
  if (steep && theta > kSixtyDegRad) {
    const double g = kHalfPi - theta;
    s += 0.0001 * theta * theta / (std::sqrt(z) * g * g);
  }
  return s;
}

}  // namespace

double AxialSigma(double z_m, double theta_rad, bool steep_angle) { return AxialSigmaFast(z_m, theta_rad, steep_angle); }

double LateralSigmaPx(double theta_rad) { return 0.8 + 0.035 * theta_rad / (kHalfPi - theta_rad); }

CameraIntrinsics ProjectorIntrinsics(const CameraIntrinsics& K) {
  CameraIntrinsics P = K;
  P.fx = P.fy = 0.75 * K.fx;
  P.cx = 0.5 * K.width - 0.5;
  P.cy = 0.5 * K.height - 0.5;
  return P;
}

Eigen::Isometry3d ProjectorPose(const Eigen::Isometry3d& X_BC, const KinectNoiseConfig& config) {
  Eigen::Isometry3d X_BP = X_BC;
  X_BP.translation() = X_BC * Eigen::Vector3d(config.projector_x_m, 0, 0);
  return X_BP;
}

namespace {

/// Lateral displacement tables: for the squared incidence cosine in bin b of kCos2Bins, the cumulative
/// probabilities of |round(sigma_L n)| <= m, n ~ N(0, 1), as 12-bit integers, m = 0..kMaxShift - 1.
/// The shift is rounded to whole pixels anyway, so drawing it from this discrete distribution is exact
/// up to the bin's sigma_L (within 0.005 px below 60 deg, 0.05 px at 85 deg) and the 1/4096 resolution
/// of the probabilities (shifts of 4 px and more, probability 1e-5 at sigma_L = 0.8 px, are dropped;
/// at grazing angles, sigma_L = 1.4 px, they keep their 1.2%).
constexpr int kCos2Bins = 512;
constexpr int kMaxShift = 8;
struct LateralTable {
  std::int32_t cdf[kCos2Bins][kMaxShift];
  LateralTable() {
    for (int b = 0; b < kCos2Bins; ++b) {
      const double c = std::sqrt((b + 0.5) / kCos2Bins);
      const double sigma = LateralSigmaPx(std::acos(c));
      for (int m = 0; m < kMaxShift; ++m) {
        const double p = std::erf((m + 0.5) / (sigma * std::sqrt(2.0)));  // P(|sigma n| < m + 1/2)
        cdf[b][m] = static_cast<std::int32_t>(p * 4096.0 + 0.5);         // 2^12
      }
    }
  }
  /// A signed whole-pixel shift from 13 random bits (1 sign + 12 magnitude).
  int Shift(int bin, std::uint32_t bits13) const {
    // |shift| = the number of thresholds below u, counted without branches for the common shifts 0-2
    // (0 and 1 are about equally likely, so a search loop would mispredict on most pixels).
    const auto u = static_cast<std::int32_t>(bits13 >> 1);
    const std::int32_t* t = cdf[bin];
    int m = (u >= t[0]) + (u >= t[1]) + (u >= t[2]);
    if (m == 3) {  // |shift| >= 3: rare (0.2% at 0 deg), so this branch predicts well
      for (int k = 3; k < kMaxShift; ++k) m += u >= t[k];
    }
    const int negative = static_cast<int>(bits13 & 1u);
    return (m ^ -negative) + negative;
  }
};

inline int Cos2Bin(float c2) { return std::min(kCos2Bins - 1, std::max(0, static_cast<int>(c2 * kCos2Bins))); }

}  // namespace

namespace {

/// Pass 1 of the noise model on one row of the clean image (no randomness): the clean depth with the
/// projector's shadows removed (`src_row`, NaN in shadow) and the squared cosine of the incidence
/// angle (`cos2_row`; no square root on the common path).
struct SurfacePass {
  const float* clean;   ///< the clean depth, W x H
  int W, H;
  const float* a;       ///< ray slopes (u - cx) / fx, W
  const float* b;       ///< ray slopes (v - cy) / fy, H
  const ProjectorView* projector;  ///< null: no shadows
  float projector_x_m;
  double tol;           ///< shadow tolerance [m]

  void Row(int v, float* src_row, float* cos2_row) const {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    // Projector pixel of camera point z (a_u, b_v, 1): the projector frame is the camera's shifted by
    // projector_x_m along x, so v_P does not depend on z and u_P = fP (a_u - x_P / z) + cx_P.
    int v0 = -1;
    if (projector) {
      const CameraIntrinsics& P = projector->intrinsics;
      const double vp = P.fy * b[v] + P.cy;
      if (vp >= 0 && vp <= P.height - 1) v0 = std::min(static_cast<int>(vp), P.height - 2);
    }
    const float* row = clean + static_cast<std::size_t>(v) * W;
    const float* up_row = v > 0 ? row - W : nullptr;
    const float* down_row = v + 1 < H ? row + W : nullptr;
    for (int u = 0; u < W; ++u) {
      const float z = row[u];
      src_row[u] = z;
      cos2_row[u] = 1.0f;
      if (std::isnan(z)) continue;
      // Tangents from the neighbour on the side with the smaller depth jump (keeps the surface's own
      // normal at occluding edges).
      const float zl = u > 0 ? row[u - 1] : NAN, zr = u + 1 < W ? row[u + 1] : NAN;
      const float zu = up_row ? up_row[u] : NAN, zd = down_row ? down_row[u] : NAN;
      const bool use_r = !std::isnan(zr) && (std::isnan(zl) || std::abs(zr - z) <= std::abs(z - zl));
      const bool use_d = !std::isnan(zd) && (std::isnan(zu) || std::abs(zd - z) <= std::abs(z - zu));
      const bool have_x = use_r || !std::isnan(zl), have_y = use_d || !std::isnan(zu);
      if (have_x && have_y) {
        // P(u, v) = z (a_u, b_v, 1); tx = P(u+1) - P(u) or P(u) - P(u-1); likewise ty; normal tx x ty.
        const float tx0 = use_r ? zr * a[u + 1] - z * a[u] : z * a[u] - zl * a[u - 1];
        const float tx2 = use_r ? zr - z : z - zl;
        const float tx1 = tx2 * b[v];
        const float ty2 = use_d ? zd - z : z - zu;
        const float ty0 = ty2 * a[u];
        const float ty1 = use_d ? zd * b[v + 1] - z * b[v] : z * b[v] - zu * b[v - 1];
        const float nx = tx1 * ty2 - tx2 * ty1, ny = tx2 * ty0 - tx0 * ty2, nz = tx0 * ty1 - tx1 * ty0;
        const float rx = a[u], ry = b[v];
        const float dot = nx * rx + ny * ry + nz;
        const float norm2 = (nx * nx + ny * ny + nz * nz) * (rx * rx + ry * ry + 1.0f);
        if (norm2 > 0) cos2_row[u] = std::min(1.0f, dot * dot / norm2);
      }
      if (v0 >= 0) {
        const CameraIntrinsics& P = projector->intrinsics;
        const double up = P.fx * (a[u] - projector_x_m / z) + P.cx;
        if (up >= 0 && up <= P.width - 1) {
          const int u0 = std::min(static_cast<int>(up), P.width - 2);
          const float* pd = &projector->depth_m[static_cast<std::size_t>(v0) * P.width + u0];
          // The projector lights the point unless all four surrounding projector pixels see a surface in
          // front of it (NaN: the projector sees nothing there, so nothing occludes). A point outside
          // the projector image counts as lit.
          const float q[4] = {pd[0], pd[1], pd[P.width], pd[P.width + 1]};
          bool lit = false;
          for (float zq : q) lit = lit || std::isnan(zq) || z <= zq + tol;
          if (!lit) src_row[u] = nan;
        }
      }
    }
  }
};

/// Rows of pass 1 kept while pass 2 runs: a ring of kRingRows rows, enough for the lateral shifts of
/// at most kMaxShift rows either way. The ring (2 x 32 rows of 640 floats = 160 KB) stays in the
/// cache, where two full-frame buffers (2.4 MB) would not.
constexpr int kRingRows = 32;
static_assert(kRingRows >= 2 * kMaxShift + 2 && (kRingRows & (kRingRows - 1)) == 0, "ring too small or not 2^k");

/// ApplyKinectNoise's argument checks (throws with the sizes that do not match).
void CheckNoiseInputs(const std::vector<float>& clean, const CameraIntrinsics& K, const KinectNoiseConfig& config,
                      const ProjectorView* projector, const Rng* rng, const std::vector<float>* out) {
  const int W = K.width, H = K.height;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  DECLUTTER_THROW_UNLESS(clean.size() == n, "ApplyKinectNoise: depth size does not match the intrinsics", clean.size(), W, H);
  DECLUTTER_THROW_UNLESS(out != nullptr && rng != nullptr, "ApplyKinectNoise: null output or rng");
  if (config.enabled && config.projector_shadows && projector != nullptr) {
    const CameraIntrinsics& P = projector->intrinsics;
    DECLUTTER_THROW_UNLESS(P.width > 1 && P.height > 1 && projector->depth_m.size() == static_cast<std::size_t>(P.width) * P.height,
                           "ApplyKinectNoise: projector depth size does not match its intrinsics", projector->depth_m.size(),
                           P.width, P.height);
  }
}

/// z' = f b / (k / steps) for the quantised disparity k / steps, tabulated for k < *table_size (z'
/// above 0.1 m at the default focal length and baseline), NaN where z' is out of [zmin, zmax]. The
/// table lives on per thread and is rebuilt only when its key (fb_steps, zmin, zmax) changes.
const float* StepDepthTable(double fb_steps, double zmin, double zmax, std::size_t* table_size) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  thread_local std::vector<float> step_depth;
  thread_local double table_key[3] = {0, 0, 0};
  *table_size = std::min<std::size_t>(static_cast<std::size_t>(fb_steps / 0.1) + 2, 1 << 16);
  if (table_key[0] != fb_steps || table_key[1] != zmin || table_key[2] != zmax || step_depth.size() != *table_size) {
    step_depth.assign(*table_size, nan);
    for (std::size_t k = 1; k < *table_size; ++k) {
      const double z = fb_steps / static_cast<double>(k);
      if (z >= zmin && z <= zmax) step_depth[k] = static_cast<float>(z);
    }
    table_key[0] = fb_steps;
    table_key[1] = zmin;
    table_key[2] = zmax;
  }
  return step_depth.data();
}

}  // namespace

void ApplyKinectNoise(const std::vector<float>& clean, const CameraIntrinsics& K, const KinectNoiseConfig& config,
                      const ProjectorView* projector, Rng* rng, std::vector<float>* out) {
  const int W = K.width, H = K.height;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  CheckNoiseInputs(clean, K, config, projector, rng, out);
  if (!config.enabled) {
    *out = clean;
    return;
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const bool shadows = config.projector_shadows && projector != nullptr;

  // Scratch buffers live on (per thread): fresh allocations would cost page faults on every frame.
  thread_local std::vector<float> ring_src, ring_cos2;  // pass 1 rows, row r in slot r % kRingRows
  thread_local std::vector<float> a, b;
  ring_src.resize(static_cast<std::size_t>(kRingRows) * W);
  ring_cos2.resize(static_cast<std::size_t>(kRingRows) * W);
  a.resize(W);  // ray slopes (u - cx) / fx and (v - cy) / fy
  b.resize(H);
  for (int u = 0; u < W; ++u) a[u] = static_cast<float>((u - K.cx) / K.fx);
  for (int v = 0; v < H; ++v) b[v] = static_cast<float>((v - K.cy) / K.fy);
  const SurfacePass surface{clean.data(), W, H, a.data(), b.data(), shadows ? projector : nullptr,
                            static_cast<float>(config.projector_x_m), config.shadow_tolerance_m};

  // Pass 2: lateral displacement, disparity with axial noise, quantisation, range.
  static const NormalSampler normal;
  static const LateralTable lateral;
  const double fb = K.fx * config.baseline_m;
  const int steps = config.subpixel_steps;
  const double fb_steps = fb * steps;
  const double cos_max = std::cos(config.max_incidence_rad);
  const float min_cos2 = static_cast<float>(cos_max * cos_max);
  const double zmin = config.range_limits ? config.min_range_m() : 0.0;
  const double zmax = config.range_limits ? config.max_range_m() : std::numeric_limits<double>::infinity();
  std::size_t table_size = 0;
  const float* const steps_z = StepDepthTable(fb_steps, zmin, zmax, &table_size);
  float* const src_z = ring_src.data();
  float* const cos2 = ring_cos2.data();
  out->resize(n);
  float* const dst = out->data();
  const bool lateral_on = config.lateral_noise, axial_on = config.axial_noise;
  const bool steep_on = config.steep_angle_noise, quantise_on = config.quantise_disparity;
  auto slot = [W](int row) { return static_cast<std::size_t>(row & (kRingRows - 1)) * W; };
  int rows_done = 0;  // pass 1 has filled rows [0, rows_done)
  for (int v = 0; v < H; ++v) {
    // Pass 1 runs ahead: a lateral shift reaches at most kMaxShift rows down.
    for (const int need = std::min(H, v + kMaxShift + 1); rows_done < need; ++rows_done)
      surface.Row(rows_done, src_z + slot(rows_done), cos2 + slot(rows_done));
    const float* const cos2_v = cos2 + slot(v);
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      std::size_t s = slot(v) + u;
      // One Rng draw per pixel: 53 bits (the draw Uniform01 would scale), 2 x 13 for the lateral
      // shifts and 27 for the axial noise.
      std::uint64_t bits = 0;
      if (lateral_on || axial_on) bits = rng->NextSeed() >> 11;
      if (lateral_on) {
        const int bin = Cos2Bin(cos2_v[u]);
        const int su = std::clamp(u + lateral.Shift(bin, static_cast<std::uint32_t>(bits & 0x1FFFu)), 0, W - 1);
        const int sv = std::clamp(v + lateral.Shift(bin, static_cast<std::uint32_t>((bits >> 13) & 0x1FFFu)), 0, H - 1);
        s = slot(sv) + su;
      }
      const double z = src_z[s];
      const float c2 = cos2[s];
      if (std::isnan(z) || c2 < min_cos2) {
        dst[i] = nan;
        continue;
      }
      const double inv_z = 1.0 / z;
      double d = fb * inv_z;  // disparity [px]
      if (axial_on) {
        double sigma_z = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
        if (steep_on && c2 < 0.25f) sigma_z = AxialSigmaFast(z, FastAcos01(std::sqrt(c2)), true);
        // sigma_d = f b sigma_z / z^2
        d += d * inv_z * sigma_z * normal.FromBits(static_cast<std::uint32_t>(bits >> 26) & 0x7FFFFFFu, rng);
      }
      if (quantise_on) {
        const double x = d * steps + 0.5;
        const std::int64_t k = x >= 1 ? static_cast<std::int64_t>(x) : 0;  // floor(x) for x > 0
        if (k < 1) {
          dst[i] = nan;
        } else if (k < static_cast<std::int64_t>(table_size)) {
          dst[i] = steps_z[k];
        } else {
          const double zm = fb_steps / static_cast<double>(k);
          dst[i] = (zm < zmin || zm > zmax) ? nan : static_cast<float>(zm);
        }
      } else {
        const double zm = d > 0 ? fb / d : std::numeric_limits<double>::infinity();
        dst[i] = (zm < zmin || zm > zmax) ? nan : static_cast<float>(zm);
      }
    }
  }
}

}  // namespace declutter::sim
