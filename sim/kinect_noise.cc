#include "sim/kinect_noise.h"

#include <algorithm>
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

inline int RoundToInt(double x) { return x >= 0 ? static_cast<int>(x + 0.5) : -static_cast<int>(0.5 - x); }

inline double AxialSigmaFast(double z, double theta, bool steep) {
  double s = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
  if (steep && theta > kSixtyDegRad) {
    const double g = kHalfPi - theta;
    s += 0.0001 * theta * theta / (std::sqrt(z) * g * g);
  }
  return s;
}

}  // namespace

void Validate(const KinectNoiseConfig& c, const std::string& where) {
  const auto fail = [&](const std::string& field, const std::string& what, double value) {
    throw BadInput(where + ": " + field + ": " + what + " (got " + std::to_string(value) + ")");
  };
  if (!(c.baseline_m > 0 && c.baseline_m < 1)) fail("baseline_m", "must be in (0, 1) m", c.baseline_m);
  if (!(std::abs(c.projector_x_m) < 1)) fail("projector_x_m", "must be in (-1, 1) m", c.projector_x_m);
  if (!(c.subpixel_steps >= 1 && c.subpixel_steps <= 1024)) fail("subpixel_steps", "must be in [1, 1024]", c.subpixel_steps);
  if (!(c.shadow_tolerance_m >= 0 && c.shadow_tolerance_m < 1))
    fail("shadow_tolerance_m", "must be in [0, 1) m", c.shadow_tolerance_m);
  if (!(c.max_incidence_deg > 0 && c.max_incidence_deg <= 90))
    fail("max_incidence_deg", "must be in (0, 90]", c.max_incidence_deg);
}

KinectNoiseConfig LoadKinectNoiseConfig(const JsonReader& r) {
  KinectNoiseConfig c;
  r.Optional("enabled", &c.enabled);
  r.Optional("baseline_m", &c.baseline_m);
  r.Optional("projector_x_m", &c.projector_x_m);
  r.Optional("quantise_disparity", &c.quantise_disparity);
  r.Optional("subpixel_steps", &c.subpixel_steps);
  r.Optional("axial_noise", &c.axial_noise);
  r.Optional("steep_angle_noise", &c.steep_angle_noise);
  r.Optional("lateral_noise", &c.lateral_noise);
  r.Optional("projector_shadows", &c.projector_shadows);
  r.Optional("shadow_tolerance_m", &c.shadow_tolerance_m);
  r.Optional("range_limits", &c.range_limits);
  r.Optional("near_mode", &c.near_mode);
  r.Optional("max_incidence_deg", &c.max_incidence_deg);
  r.RejectUnknownKeys();
  Validate(c, r.Where());
  return c;
}

nlohmann::json ToJson(const KinectNoiseConfig& c) {
  return {{"enabled", c.enabled},
          {"baseline_m", c.baseline_m},
          {"projector_x_m", c.projector_x_m},
          {"quantise_disparity", c.quantise_disparity},
          {"subpixel_steps", c.subpixel_steps},
          {"axial_noise", c.axial_noise},
          {"steep_angle_noise", c.steep_angle_noise},
          {"lateral_noise", c.lateral_noise},
          {"projector_shadows", c.projector_shadows},
          {"shadow_tolerance_m", c.shadow_tolerance_m},
          {"range_limits", c.range_limits},
          {"near_mode", c.near_mode},
          {"max_incidence_deg", c.max_incidence_deg}};
}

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

void ApplyKinectNoise(const std::vector<float>& clean, const CameraIntrinsics& K, const KinectNoiseConfig& config,
                      const ProjectorView* projector, Rng* rng, std::vector<float>* out) {
  const int W = K.width, H = K.height;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  DECLUTTER_THROW_UNLESS(clean.size() == n, "ApplyKinectNoise: depth size does not match the intrinsics", clean.size(), W, H);
  DECLUTTER_THROW_UNLESS(out != nullptr && rng != nullptr, "ApplyKinectNoise: null output or rng");
  if (!config.enabled) {
    *out = clean;
    return;
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const bool shadows = config.projector_shadows && projector != nullptr;
  if (shadows) {
    const CameraIntrinsics& P = projector->intrinsics;
    DECLUTTER_THROW_UNLESS(P.width > 1 && P.height > 1 && projector->depth_m.size() == static_cast<std::size_t>(P.width) * P.height,
                           "ApplyKinectNoise: projector depth size does not match its intrinsics", projector->depth_m.size(),
                           P.width, P.height);
  }

  // Pass 1, on the clean image: incidence angle per pixel, and the projector's shadows.
  std::vector<float> src(clean);  // clean depth with shadowed pixels removed
  std::vector<float> theta(n, 0.0f);
  std::vector<double> a(W), b(H);  // ray slopes (u - cx) / fx and (v - cy) / fy
  for (int u = 0; u < W; ++u) a[u] = (u - K.cx) / K.fx;
  for (int v = 0; v < H; ++v) b[v] = (v - K.cy) / K.fy;
  const double tol = config.shadow_tolerance_m;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const double z = clean[i];
      if (std::isnan(z)) continue;
      // Tangents from the neighbour on the side with the smaller depth jump (keeps the surface's own
      // normal at occluding edges).
      const double zl = u > 0 ? clean[i - 1] : NAN, zr = u + 1 < W ? clean[i + 1] : NAN;
      const double zu = v > 0 ? clean[i - W] : NAN, zd = v + 1 < H ? clean[i + W] : NAN;
      const bool use_r = !std::isnan(zr) && (std::isnan(zl) || std::abs(zr - z) <= std::abs(z - zl));
      const bool use_d = !std::isnan(zd) && (std::isnan(zu) || std::abs(zd - z) <= std::abs(z - zu));
      const bool have_x = use_r || !std::isnan(zl), have_y = use_d || !std::isnan(zu);
      if (have_x && have_y) {
        // P(u, v) = z (a_u, b_v, 1); tx = P(u+1) - P(u) or P(u) - P(u-1); likewise ty.
        const double tx0 = use_r ? zr * a[u + 1] - z * a[u] : z * a[u] - zl * a[u - 1];
        const double tx2 = use_r ? zr - z : z - zl;
        const double tx1 = tx2 * b[v];
        const double ty2 = use_d ? zd - z : z - zu;
        const double ty0 = ty2 * a[u];
        const double ty1 = use_d ? zd * b[v + 1] - z * b[v] : z * b[v] - zu * b[v - 1];
        const double nx = tx1 * ty2 - tx2 * ty1, ny = tx2 * ty0 - tx0 * ty2, nz = tx0 * ty1 - tx1 * ty0;
        const double rx = a[u], ry = b[v];
        const double dot = std::abs(nx * rx + ny * ry + nz);
        const double norm2 = (nx * nx + ny * ny + nz * nz) * (rx * rx + ry * ry + 1.0);
        if (norm2 > 0) theta[i] = static_cast<float>(FastAcos01(std::min(1.0, dot / std::sqrt(norm2))));
      }
      if (shadows) {
        const CameraIntrinsics& P = projector->intrinsics;
        const double up = P.fx * (z * a[u] - config.projector_x_m) / z + P.cx;
        const double vp = P.fy * (z * b[v]) / z + P.cy;
        if (up >= 0 && vp >= 0 && up <= P.width - 1 && vp <= P.height - 1) {
          const int u0 = std::min(static_cast<int>(up), P.width - 2), v0 = std::min(static_cast<int>(vp), P.height - 2);
          const float* pd = &projector->depth_m[static_cast<std::size_t>(v0) * P.width + u0];
          // The projector lights the point unless all four surrounding projector pixels see a surface in
          // front of it (NaN: the projector sees nothing there, so nothing occludes).
          const float q[4] = {pd[0], pd[1], pd[P.width], pd[P.width + 1]};
          bool lit = false;
          for (float zq : q) lit = lit || std::isnan(zq) || z <= zq + tol;
          if (!lit) src[i] = nan;
        }
      }
    }
  }

  // Pass 2: lateral displacement, disparity with axial noise, quantisation, range.
  static const NormalSampler normal;
  const double fb = K.fx * config.baseline_m;
  const double steps = config.subpixel_steps;
  const double max_theta = config.max_incidence_deg * M_PI / 180.0;
  const double zmin = config.range_limits ? config.min_range_m() : 0.0;
  const double zmax = config.range_limits ? config.max_range_m() : std::numeric_limits<double>::infinity();
  out->resize(n);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      std::size_t s = i;
      if (config.lateral_noise) {
        const double sigma = LateralSigmaPx(std::min<double>(theta[i], max_theta));
        const int su = std::clamp(RoundToInt(u + sigma * normal(rng)), 0, W - 1);
        const int sv = std::clamp(RoundToInt(v + sigma * normal(rng)), 0, H - 1);
        s = static_cast<std::size_t>(sv) * W + su;
      }
      const double z = src[s];
      if (std::isnan(z) || theta[s] > max_theta) {
        (*out)[i] = nan;
        continue;
      }
      double d = fb / z;  // disparity [px]
      if (config.axial_noise) d += fb / (z * z) * AxialSigmaFast(z, theta[s], config.steep_angle_noise) * normal(rng);
      if (config.quantise_disparity) d = std::floor(d * steps + 0.5) / steps;
      const double zm = d > 0 ? fb / d : std::numeric_limits<double>::infinity();
      (*out)[i] = (zm < zmin || zm > zmax) ? nan : static_cast<float>(zm);
    }
  }
}

}  // namespace declutter::sim
