// The Kinect noise model: statistics against the model's prediction, disparity quantisation, projector
// shadows, range limits, determinism, config loading; and the synthetic Kinect end to end.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>

#include "common/error.h"
#include "sim/kinect.h"
#include "sim/kinect_noise.h"
#include "sim/normal_sampler.h"
#include "tests/sim/inline_model.h"

namespace declutter::sim {
namespace {

using perception::CameraIntrinsics;
using testing::LoadInlineModel;
using testing::MakeData;

/// A table (large box, top at z = 0), optionally a box of height `box_h` at x in [-0.05, 0.15],
/// y in [-0.05, 0.11], and the camera `camera_h` above the table looking straight down.
std::string TableXml(double camera_h, double box_h) {
  std::string xml = R"(<mujoco><visual><global offwidth="640" offheight="480"/></visual><worldbody>
    <geom name="table_top" type="box" pos="0 0 -0.05" size="3 3 0.05"/>)";
  if (box_h > 0) {
    xml += "<body name=\"object_1\" pos=\"0.05 0.03 " + std::to_string(box_h / 2) + "\"><geom name=\"object_1\" type=\"box\" size=\"0.1 0.08 " +
           std::to_string(box_h / 2) + "\"/></body>";
  }
  xml += "<camera name=\"kinect\" pos=\"0 0 " + std::to_string(camera_h) + "\" xyaxes=\"1 0 0 0 1 0\"/></worldbody></mujoco>";
  return xml;
}

/// Clean depth and projector view of a model, rendered once.
struct Rendered {
  std::vector<float> depth;
  ProjectorView projector;
};
Rendered Render(const std::string& xml, const KinectNoiseConfig& noise = {}) {
  auto model = LoadInlineModel(xml);
  auto data = MakeData(model.get());
  OffscreenRenderer renderer(model.get());
  const CameraIntrinsics K;
  const Eigen::Isometry3d X_BC = renderer.CameraPose(*data);
  Rendered r;
  renderer.RenderDepth(data.get(), X_BC, K, &r.depth);
  r.projector.intrinsics = ProjectorIntrinsics(K);
  renderer.RenderDepth(data.get(), ProjectorPose(X_BC, noise), r.projector.intrinsics, &r.projector.depth_m);
  return r;
}

/// The model's prediction, computed independently of the implementation: sigma_z (Nguyen) as a
/// disparity deviation, then the exact standard deviation of the depth after rounding the disparity to
/// 1/8 px (sum over the quantisation bins of a Gaussian).
double PredictedStddevForSigma(double z, double sigma_z, double fx, double baseline) {
  const double fb = fx * baseline, d = fb / z, sigma_d = fb * sigma_z / (z * z);
  const auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  double mean = 0, mean2 = 0;
  for (int k = static_cast<int>(8 * (d - 8 * sigma_d)); k <= static_cast<int>(8 * (d + 8 * sigma_d)) + 1; ++k) {
    const double p = Phi(((k + 0.5) / 8 - d) / sigma_d) - Phi(((k - 0.5) / 8 - d) / sigma_d);
    const double zk = fb / (k / 8.0);
    mean += p * zk;
    mean2 += p * zk * zk;
  }
  return std::sqrt(mean2 - mean * mean);
}
double PredictedStddev(double z, double fx, double baseline) {
  return PredictedStddevForSigma(z, 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4), fx, baseline);
}

TEST_CASE("normal sampler: moments and tails of N(0, 1)", "[sim][noise]") {
  const NormalSampler normal;
  Rng rng(7);
  const int n = 400000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond2 = 0, beyond_r = 0;
  for (int i = 0; i < n; ++i) {
    const double x = normal(&rng);
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond2 += std::abs(x) > 2.0;
    beyond_r += std::abs(x) > 3.5;  // inside the ziggurat's tail (r = 3.44)
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  CHECK(std::abs(mean) < 0.006);
  CHECK(var == Approx(1.0).epsilon(0.01));
  CHECK(sum4 / n == Approx(3.0).epsilon(0.03));
  CHECK(beyond2 / double(n) == Approx(0.0455).epsilon(0.05));
  CHECK(beyond_r / double(n) == Approx(4.65e-4).epsilon(0.2));
  // The same from 27 given bits per draw.
  sum = sum2 = sum4 = 0;
  beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const auto bits = static_cast<std::uint32_t>(rng.UniformInt(0, (1 << 27) - 1));
    const double x = normal.FromBits(bits, &rng);
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond2 += std::abs(x) > 2.0;
  }
  CHECK(std::abs(sum / n) < 0.006);
  CHECK(sum2 / n == Approx(1.0).epsilon(0.01));
  CHECK(sum4 / n == Approx(3.0).epsilon(0.03));
  CHECK(beyond2 / double(n) == Approx(0.0455).epsilon(0.05));
}

TEST_CASE("kinect noise: Nguyen coefficients as tabulated in docs/facts/kinect.md", "[sim][noise]") {
  CHECK(AxialSigma(1.0, 0.0, true) == Approx(0.001884));
  CHECK(AxialSigma(1.5, 0.0, true) == Approx(0.003499));
  CHECK(AxialSigma(1.5, 0.9, true) == Approx(0.003499));  // below 60 deg: no angle term
  CHECK(AxialSigma(1.0, 70 * M_PI / 180, true) > AxialSigma(1.0, 70 * M_PI / 180, false));
  CHECK(LateralSigmaPx(0.0) == Approx(0.8));
  CHECK(LateralSigmaPx(M_PI / 4) == Approx(0.835));
  CHECK(LateralSigmaPx(M_PI / 3) == Approx(0.87));
}

TEST_CASE("kinect noise: per-pixel std on a flat plane matches the model, depths are disparity steps", "[sim][noise]") {
  for (const double z : {1.0, 1.5}) {
    CAPTURE(z);
    const Rendered r = Render(TableXml(z, 0));
    const CameraIntrinsics K;
    const KinectNoiseConfig config;  // everything on
    const int frames = 40;
    // Pixels on a grid over the whole image.
    std::vector<std::size_t> pixels;
    for (int v = 4; v < K.height; v += 11)
      for (int u = 4; u < K.width; u += 11) pixels.push_back(static_cast<std::size_t>(v) * K.width + u);
    std::vector<double> sum(pixels.size(), 0), sum2(pixels.size(), 0);
    Rng rng(123);
    std::vector<float> noisy;
    std::size_t off_step = 0, invalid = 0;
    const double fb = K.fx * config.baseline_m;
    for (int f = 0; f < frames; ++f) {
      ApplyKinectNoise(r.depth, K, config, &r.projector, &rng, &noisy);
      for (float zn : noisy) {
        if (std::isnan(zn)) {
          ++invalid;
          continue;
        }
        const double k = 8 * fb / zn;  // the disparity in 1/8 px: an integer on the sensor
        off_step += std::abs(k - std::round(k)) > 1e-3;
      }
      for (std::size_t i = 0; i < pixels.size(); ++i) {
        sum[i] += noisy[pixels[i]];
        sum2[i] += static_cast<double>(noisy[pixels[i]]) * noisy[pixels[i]];
      }
    }
    CHECK(invalid == 0);   // a flat plane in range, seen at < 60 deg, casts no shadow
    CHECK(off_step == 0);  // every depth is one of the quantised disparity steps
    std::vector<double> stddev(pixels.size());
    double mean_var = 0;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const double m = sum[i] / frames;
      const double var = (sum2[i] - frames * m * m) / (frames - 1);
      stddev[i] = std::sqrt(std::max(0.0, var));
      mean_var += var / pixels.size();
    }
    std::nth_element(stddev.begin(), stddev.begin() + stddev.size() / 2, stddev.end());
    const double predicted = PredictedStddev(z, K.fx, config.baseline_m);
    INFO("predicted " << predicted << " m, median per-pixel " << stddev[stddev.size() / 2] << " m, rms "
                      << std::sqrt(mean_var) << " m");
    CHECK(stddev[stddev.size() / 2] == Approx(predicted).epsilon(0.25));
    CHECK(std::sqrt(mean_var) == Approx(predicted).epsilon(0.25));
    CHECK(std::sqrt(mean_var) == Approx(predicted).epsilon(0.05));  // the pooled estimate is much tighter
  }
}

TEST_CASE("kinect noise: steep surfaces get Nguyen's angle term from the depth gradients", "[sim][noise]") {
  // A plane tilted 70 deg about the world y axis under the camera: incidence angles 62-81 deg across
  // the valid part of the image. Lateral noise off, so a pixel's spread is axial noise + quantisation.
  const double alpha = 70 * M_PI / 180;
  const Rendered r = Render(R"(<mujoco><compiler angle="radian"/><visual><global offwidth="640" offheight="480"/></visual>
    <worldbody><geom name="table_top" type="box" pos="0 0 0" size="1.5 1.5 0.01" euler="0 )" +
                            std::to_string(alpha) + R"( 0"/>
    <camera name="kinect" pos="0 0 1" xyaxes="1 0 0 0 1 0"/></worldbody></mujoco>)");
  const CameraIntrinsics K;
  const Eigen::Vector3d n_B(std::sin(alpha), 0, std::cos(alpha));  // the plane's normal
  KinectNoiseConfig with_angle;
  with_angle.lateral_noise = false;
  KinectNoiseConfig without_angle = with_angle;
  without_angle.steep_angle_noise = false;
  struct Pixel {
    std::size_t index;
    double predicted;  // with the angle term
  };
  std::vector<Pixel> pixels;
  for (int v = 20; v < K.height - 20; v += 9) {
    for (int u = 0; u < K.width; u += 3) {
      const std::size_t i = static_cast<std::size_t>(v) * K.width + u;
      const double z = r.depth[i];
      if (!(z > 0.85 && z < 2.0)) continue;
      // The ray in B: optical (a, b, 1) -> world (a, -b, -1) for this camera.
      const Eigen::Vector3d ray_B((u - K.cx) / K.fx, -(v - K.cy) / K.fy, -1.0);
      const double theta = std::acos(std::abs(n_B.dot(ray_B)) / ray_B.norm());
      if (theta < 62 * M_PI / 180 || theta > 80 * M_PI / 180) continue;
      const double sigma_z = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4) +
                             0.0001 * theta * theta / (std::sqrt(z) * (M_PI / 2 - theta) * (M_PI / 2 - theta));
      pixels.push_back({i, PredictedStddevForSigma(z, sigma_z, K.fx, with_angle.baseline_m)});
    }
  }
  REQUIRE(pixels.size() > 500);
  const auto median_ratio = [&](const KinectNoiseConfig& config) {
    const int frames = 40;
    std::vector<double> sum(pixels.size(), 0), sum2(pixels.size(), 0);
    Rng rng(11);
    std::vector<float> noisy;
    for (int f = 0; f < frames; ++f) {
      ApplyKinectNoise(r.depth, K, config, &r.projector, &rng, &noisy);
      for (std::size_t k = 0; k < pixels.size(); ++k) {
        const double z = noisy[pixels[k].index];
        REQUIRE(std::isfinite(z));
        sum[k] += z;
        sum2[k] += z * z;
      }
    }
    std::vector<double> ratio(pixels.size());
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      const double m = sum[k] / frames;
      ratio[k] = std::sqrt(std::max(0.0, (sum2[k] - frames * m * m) / (frames - 1))) / pixels[k].predicted;
    }
    std::nth_element(ratio.begin(), ratio.begin() + ratio.size() / 2, ratio.end());
    return ratio[ratio.size() / 2];
  };
  const double with = median_ratio(with_angle), without = median_ratio(without_angle);
  INFO("median measured / predicted: with the angle term " << with << ", without " << without);
  CHECK(with == Approx(1.0).epsilon(0.25));
  CHECK(without < 0.8);  // the angle term is a large part of the spread at these angles
}

TEST_CASE("kinect noise: lateral noise moves depth edges by N(0, sigma_L^2) pixels", "[sim][noise]") {
  // The left edge of a box top 0.9 m away lies at u = 282.51: column 283 is the box's, 282 the
  // table's. With only lateral noise on, pixel (283, v) shows the table when its u shift is <= -1,
  // probability Phi(-0.5 / sigma_L); pixel (284, v) when the shift is <= -2: Phi(-1.5 / sigma_L).
  const Rendered r = Render(TableXml(1.0, 0.1));
  const CameraIntrinsics K;
  KinectNoiseConfig lateral_only;
  lateral_only.axial_noise = lateral_only.quantise_disparity = lateral_only.projector_shadows = false;
  const double theta = std::atan(std::hypot(283 - K.cx, 230 - K.cy) / K.fx);  // the box top faces the camera
  const double sigma = LateralSigmaPx(theta);
  const auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  REQUIRE(r.depth[230 * K.width + 283] == Approx(0.9).margin(1e-4));
  REQUIRE(r.depth[230 * K.width + 282] == Approx(1.0).margin(1e-4));
  Rng rng(21);
  std::vector<float> out;
  int samples = 0, table_at_283 = 0, table_at_284 = 0, moved_without_lateral = 0;
  for (int f = 0; f < 30; ++f) {
    ApplyKinectNoise(r.depth, K, lateral_only, nullptr, &rng, &out);
    for (int v = 200; v < 260; ++v, ++samples) {
      table_at_283 += std::abs(out[v * K.width + 283] - 1.0f) < 1e-3f;
      table_at_284 += std::abs(out[v * K.width + 284] - 1.0f) < 1e-3f;
    }
  }
  CHECK(table_at_283 / double(samples) == Approx(Phi(-0.5 / sigma)).margin(0.03));   // 0.267
  CHECK(table_at_284 / double(samples) == Approx(Phi(-1.5 / sigma)).margin(0.012));  // 0.031
  KinectNoiseConfig none = lateral_only;
  none.lateral_noise = false;
  ApplyKinectNoise(r.depth, K, none, nullptr, &rng, &out);
  for (int v = 200; v < 260; ++v) moved_without_lateral += out[v * K.width + 283] != r.depth[v * K.width + 283];
  CHECK(moved_without_lateral == 0);
}

TEST_CASE("kinect noise: lateral noise moves horizontal depth edges by N(0, sigma_L^2) rows, image borders included",
          "[sim][noise]") {
  // A synthetic step (no rendering): rows v < 240 at 1.0 m, the others at 1.3 m, fronto-parallel. With
  // only lateral noise on, pixel (u, 240) shows the near depth when its v shift is <= -1, probability
  // Phi(-0.5 / sigma_L), (u, 241) when it is <= -2, and (u, 239) the far depth when it is >= +1. Pass 2
  // reads rows up to 8 away through a ring of pass 1's rows: a wrong row, or one left from the
  // previous call (a frame at 2.0 m first), would show here or as a depth that is neither step.
  const CameraIntrinsics K;
  const int W = K.width, H = K.height;
  std::vector<float> step(static_cast<std::size_t>(W) * H), other(step.size(), 2.0f);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) step[static_cast<std::size_t>(v) * W + u] = v < 240 ? 1.0f : 1.3f;
  KinectNoiseConfig lateral_only;
  lateral_only.axial_noise = lateral_only.quantise_disparity = lateral_only.projector_shadows = false;
  const auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  // At u = 300..339 and v = 239..241 the incidence angle is within 0.5 deg of its value at (320, 240).
  const double sigma = LateralSigmaPx(std::atan(std::hypot(320 - K.cx, 240 - K.cy) / K.fx));
  Rng rng(5);
  std::vector<float> out;
  int samples = 0, near_at_240 = 0, near_at_241 = 0, far_at_239 = 0, neither = 0;
  for (int f = 0; f < 30; ++f) {
    ApplyKinectNoise(other, K, lateral_only, nullptr, &rng, &out);
    ApplyKinectNoise(step, K, lateral_only, nullptr, &rng, &out);
    for (float z : out) neither += std::abs(z - 1.0f) > 1e-3f && std::abs(z - 1.3f) > 1e-3f;
    for (int u = 300; u < 340; ++u, ++samples) {
      near_at_240 += std::abs(out[240 * W + u] - 1.0f) < 1e-3f;
      near_at_241 += std::abs(out[241 * W + u] - 1.0f) < 1e-3f;
      far_at_239 += std::abs(out[239 * W + u] - 1.3f) < 1e-3f;
    }
  }
  CHECK(neither == 0);
  CHECK(near_at_240 / double(samples) == Approx(Phi(-0.5 / sigma)).margin(0.03));
  CHECK(far_at_239 / double(samples) == Approx(Phi(-0.5 / sigma)).margin(0.03));
  CHECK(near_at_241 / double(samples) == Approx(Phi(-1.5 / sigma)).margin(0.012));
  // Far from the step every pixel keeps its depth, the first and last rows (shifts clamped) too.
  for (int u = 0; u < W; ++u) {
    CHECK(out[u] == 1.0f);
    CHECK(out[static_cast<std::size_t>(H - 1) * W + u] == 1.3f);
  }
}

TEST_CASE("kinect noise: projector shadows fall on the side away from the projector", "[sim][noise]") {
  KinectNoiseConfig only_shadows;
  only_shadows.lateral_noise = only_shadows.axial_noise = only_shadows.quantise_disparity = false;
  only_shadows.range_limits = false;
  const CameraIntrinsics K;
  Rng rng(1);
  std::vector<float> out;
  // Box top 0.7 m from the camera, table at 1.0 m, projector 7.5 cm to the right (+x, +u). The shadow of
  // the box's left edge x = -0.05 on the table runs from x = 0.075 - 0.125 / 0.7 = -0.1036 to where the
  // camera's view of the table starts, x = -0.05 / 0.7 = -0.0714: u in [254.9, 273.4].
  {
    const Rendered r = Render(TableXml(1.0, 0.3), only_shadows);
    ApplyKinectNoise(r.depth, K, only_shadows, &r.projector, &rng, &out);
    int left = 0, elsewhere = 0;
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        if (!std::isnan(out[v * K.width + u])) continue;
        (u >= 253 && u <= 275 ? left : elsewhere)++;
      }
    // Rows v in [165, 267] through the box (y_C in [-0.11, 0.05] at 0.7 m: v in [145, 276]).
    const int v = 235;
    int row = 0;
    for (int u = 240; u < 290; ++u) row += std::isnan(out[v * K.width + u]);
    CHECK(row >= 15);
    CHECK(row <= 20);
    CHECK(left > 15 * 100);
    CHECK(elsewhere == 0);
  }
  // The projector on the other side: the shadow moves to the right of the box (x from 0.15 / 0.7 =
  // 0.214 to -0.075 + 0.225 / 0.7 = 0.246: u in [437.9, 456.3]).
  {
    KinectNoiseConfig mirrored = only_shadows;
    mirrored.projector_x_m = -0.075;
    const Rendered r = Render(TableXml(1.0, 0.3), mirrored);
    ApplyKinectNoise(r.depth, K, mirrored, &r.projector, &rng, &out);
    int right = 0, elsewhere = 0;
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        if (!std::isnan(out[v * K.width + u])) continue;
        (u >= 436 && u <= 458 ? right : elsewhere)++;
      }
    CHECK(right > 15 * 100);
    CHECK(elsewhere == 0);
  }
  // An empty table: no shadow anywhere, with the full noise model on.
  {
    const Rendered r = Render(TableXml(1.0, 0.0));
    ApplyKinectNoise(r.depth, K, KinectNoiseConfig(), &r.projector, &rng, &out);
    int invalid = 0;
    for (float z : out) invalid += std::isnan(z);
    CHECK(invalid == 0);
  }
}

TEST_CASE("kinect noise: range limits, near mode and noise off", "[sim][noise]") {
  CameraIntrinsics K;
  K.width = 64;
  K.height = 48;
  Rng rng(3);
  std::vector<float> out;
  const auto valid = [&](double z, const KinectNoiseConfig& c) {
    ApplyKinectNoise(std::vector<float>(K.width * K.height, static_cast<float>(z)), K, c, nullptr, &rng, &out);
    int n = 0;
    for (float x : out) n += !std::isnan(x);
    return n;
  };
  KinectNoiseConfig c;
  CHECK(valid(0.6, c) == 0);
  CHECK(valid(4.5, c) == 0);
  CHECK(valid(2.0, c) == K.width * K.height);
  c.near_mode = true;
  CHECK(valid(0.6, c) == K.width * K.height);
  CHECK(valid(3.5, c) == 0);
  c = KinectNoiseConfig();
  c.enabled = false;
  const std::vector<float> clean(K.width * K.height, 0.3f);
  ApplyKinectNoise(clean, K, c, nullptr, &rng, &out);
  CHECK(out == clean);
}

TEST_CASE("kinect noise: config loads from JSON and names bad fields", "[sim][noise]") {
  const nlohmann::json j = nlohmann::json::parse(R"({"lateral_noise": false, "near_mode": true, "subpixel_steps": 4})");
  const KinectNoiseConfig c = ConfigFromJson<KinectNoiseConfig>(j, "noise.json");
  CHECK(!c.lateral_noise);
  CHECK(c.near_mode);
  CHECK(c.subpixel_steps == 4);
  CHECK(c.axial_noise);
  CHECK(ConfigFromJson<KinectNoiseConfig>(ConfigToJson(c), "round trip").subpixel_steps == 4);
  const nlohmann::json typo = nlohmann::json::parse(R"({"lateral_nois": false})");
  CHECK_THROWS_WITH(ConfigFromJson<KinectNoiseConfig>(typo, "noise.json"), Catch::Contains("lateral_nois"));
  const nlohmann::json bad = nlohmann::json::parse(R"({"baseline_m": -1})");
  CHECK_THROWS_WITH(ConfigFromJson<KinectNoiseConfig>(bad, "noise.json"), Catch::Contains("baseline_m"));
}

TEST_CASE("synthetic kinect: same seed same frame bit for bit, different seed different noise", "[sim][noise]") {
  auto model = LoadInlineModel(TableXml(1.0, 0.1));
  auto data = MakeData(model.get());
  KinectConfig config;
  config.rgb = config.labels = false;
  SyntheticKinect a(model.get(), config, 5), b(model.get(), config, 5), c(model.get(), config, 6);
  const perception::DepthFrame fa = a.Capture(data.get()), fb = b.Capture(data.get()), fc = c.Capture(data.get());
  REQUIRE(fa.depth_m.size() == 640u * 480u);
  CHECK(std::memcmp(fa.depth_m.data(), fb.depth_m.data(), fa.depth_m.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(fa.depth_m.data(), fc.depth_m.data(), fa.depth_m.size() * sizeof(float)) != 0);
  // The next frame of the same sensor differs from its first.
  const perception::DepthFrame fa2 = a.Capture(data.get());
  CHECK(std::memcmp(fa.depth_m.data(), fa2.depth_m.data(), fa.depth_m.size() * sizeof(float)) != 0);
  CHECK(fa.metadata.at("seed") == 5);
  CHECK(fa2.metadata.at("frame_index") == 1);
  CHECK(!fa.metadata.at("gl_renderer").get<std::string>().empty());
}

TEST_CASE("synthetic kinect: noise off gives the clean depth, labels and rgb filled", "[sim][noise]") {
  auto model = LoadInlineModel(TableXml(1.0, 0.1));
  auto data = MakeData(model.get());
  KinectConfig config;
  config.noise.enabled = false;
  SyntheticKinect kinect(model.get(), config, 1);
  const perception::DepthFrame f = kinect.Capture(data.get());
  CHECK(f.depth_m == kinect.last_clean_depth());
  REQUIRE(f.labels.size() == f.size());
  REQUIRE(f.rgb.size() == 3 * f.size());
  // The box top (object_1, top at z = 0.1) at the centre of its projection, 0.9 m away.
  const int u = static_cast<int>(std::lround(f.intrinsics.fx * 0.05 / 0.9 + f.intrinsics.cx));
  const int v = static_cast<int>(std::lround(f.intrinsics.fy * -0.03 / 0.9 + f.intrinsics.cy));
  CHECK(f.labels[v * f.intrinsics.width + u] == 1);
  CHECK(f.depth(u, v) == Approx(0.9).margin(1e-4));
  CHECK(f.labels[10] == perception::kLabelTable);
  CHECK((f.X_BC.translation() - Eigen::Vector3d(0, 0, 1)).norm() < 1e-9);
}

}  // namespace
}  // namespace declutter::sim
