// Off-screen rendering: metric depth against analytic geometry, the off-centre principal point, the
// label image, headless OSMesa.

#include <catch2/catch.hpp>

#include <cmath>
#include <tuple>

#include "common/error.h"
#include "sim/offscreen_renderer.h"
#include "tests/sim/inline_model.h"

namespace declutter::sim {
namespace {

using perception::CameraIntrinsics;
using testing::LoadInlineModel;
using testing::MakeData;

// A table top at z = 0 over a floor at z = -0.5, a box (object_3, top face at z = 0.1), a cylinder
// (body object_7, unnamed geom), an arm link and a bin wall; the camera 1 m above the table looking
// straight down, image up = +y of the world.
constexpr const char* kSceneXml = R"(
<mujoco>
  <visual><global offwidth="640" offheight="480"/></visual>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -0.5" size="3 3 0.1"/>
    <geom name="table_top" type="box" pos="0 0 -0.02" size="0.4 0.4 0.02"/>
    <geom name="bin_wall" type="box" pos="-0.3 0.3 0.05" size="0.05 0.05 0.05"/>
    <body name="object_3" pos="0.05 0.03 0.05">
      <geom name="object_3" type="box" size="0.1 0.08 0.05"/>
    </body>
    <body name="object_7" pos="-0.2 -0.15 0.04">
      <geom type="cylinder" size="0.04 0.04"/>
    </body>
    <body name="forearm_link" pos="0.3 -0.3 0.2">
      <geom type="sphere" size="0.03"/>
      <body name="wrist_part" pos="0 0.1 0"><geom type="sphere" size="0.02"/></body>
    </body>
    <camera name="kinect" pos="0 0 1" xyaxes="1 0 0 0 1 0"/>
  </worldbody>
</mujoco>)";

int Px(double x) { return static_cast<int>(std::lround(x)); }

TEST_CASE("renderer: camera pose is the optical frame of the model camera", "[sim][render]") {
  auto model = LoadInlineModel(kSceneXml);
  auto data = MakeData(model.get());
  OffscreenRenderer renderer(model.get());
  const Eigen::Isometry3d X_BC = renderer.CameraPose(*data);
  CHECK((X_BC.translation() - Eigen::Vector3d(0, 0, 1)).norm() < 1e-12);
  CHECK((X_BC.linear().col(0) - Eigen::Vector3d(1, 0, 0)).norm() < 1e-12);   // x right
  CHECK((X_BC.linear().col(1) - Eigen::Vector3d(0, -1, 0)).norm() < 1e-12);  // y down = -image up
  CHECK((X_BC.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm() < 1e-12);  // z forward
  CHECK(!renderer.gl_renderer().empty());
  CHECK(!renderer.gl_version().empty());
}

TEST_CASE("renderer: depth of a box top equals the analytic distance, edges at the right pixels", "[sim][render]") {
  auto model = LoadInlineModel(kSceneXml);
  auto data = MakeData(model.get());
  OffscreenRenderer renderer(model.get());
  const CameraIntrinsics K;  // Kinect v1: fx = fy = 575.8157, cx = 314.5, cy = 235.5 (off-centre)
  const Eigen::Isometry3d X_BC = renderer.CameraPose(*data);
  std::vector<float> depth;
  std::vector<std::uint8_t> rgb;
  renderer.RenderDepth(data.get(), X_BC, K, &depth, &rgb);
  REQUIRE(depth.size() == 640u * 480u);
  REQUIRE(rgb.size() == 3u * 640u * 480u);

  // The top face x in [-0.05, 0.15], y in [-0.05, 0.11] at z = 0.1 is 0.9 m from the camera; in the
  // optical frame x_C = x, y_C = -y. It covers the pixel centres u in [282.51, 410.47], v in [165.12, 267.49].
  const double z_top = 0.9;
  const double u0 = K.fx * -0.05 / z_top + K.cx, u1 = K.fx * 0.15 / z_top + K.cx;
  const double v0 = K.fy * -0.11 / z_top + K.cy, v1 = K.fy * 0.05 / z_top + K.cy;
  double max_depth_error = 0, max_plane_error = 0;
  int face_pixels = 0, outside_face = 0;
  for (int v = static_cast<int>(std::ceil(v0)); v <= static_cast<int>(std::floor(v1)); ++v) {
    for (int u = static_cast<int>(std::ceil(u0)); u <= static_cast<int>(std::floor(u1)); ++u) {
      const float z = depth[v * K.width + u];
      REQUIRE(std::isfinite(z));
      max_depth_error = std::max(max_depth_error, std::abs(z - z_top));
      // Back-projection with the same intrinsics lands on the face.
      perception::DepthFrame frame;
      const Eigen::Vector3d p_B = X_BC * frame.PointC(u, v, z);
      max_plane_error = std::max(max_plane_error, std::abs(p_B.z() - 0.1));
      outside_face += !(p_B.x() > -0.05 - 1e-3 && p_B.x() < 0.15 + 1e-3 && p_B.y() > -0.05 - 1e-3 && p_B.y() < 0.11 + 1e-3);
      ++face_pixels;
    }
  }
  CHECK(face_pixels == 128 * 102);
  CHECK(outside_face == 0);
  CHECK(max_depth_error < 1e-3);
  CHECK(max_plane_error < 1e-3);
  // Measured precision (0.6 um here): far below the 1 mm bound and the Kinect's 2.6 mm disparity step
  // at 0.9 m.
  CHECK(max_depth_error < 1e-5);
  // The pixels just outside the face see the table 1.0 m away: the principal point is where K says
  // (a centred principal point, cx = 319.5, would shift these edges by 5 px).
  const int v_mid = Px(0.5 * (v0 + v1)), u_mid = Px(0.5 * (u0 + u1));
  CHECK(std::abs(depth[v_mid * K.width + static_cast<int>(std::floor(u0))] - 1.0) < 1e-3);
  CHECK(std::abs(depth[v_mid * K.width + static_cast<int>(std::ceil(u1))] - 1.0) < 1e-3);
  CHECK(std::abs(depth[static_cast<int>(std::floor(v0)) * K.width + u_mid] - 1.0) < 1e-3);
  CHECK(std::abs(depth[static_cast<int>(std::ceil(v1)) * K.width + u_mid] - 1.0) < 1e-3);
}

TEST_CASE("renderer: other intrinsics render where they project", "[sim][render]") {
  // Burrus-like (square pixels, principal point right of and below the centre) and a centred one.
  auto model = LoadInlineModel(kSceneXml);
  auto data = MakeData(model.get());
  OffscreenRenderer renderer(model.get());
  const Eigen::Isometry3d X_BC = renderer.CameraPose(*data);
  for (const auto& [f, cx, cy] : {std::tuple<double, double, double>{594.214, 339.308, 242.739}, {525.0, 319.5, 239.5}}) {
    CAPTURE(f, cx, cy);
    CameraIntrinsics K;
    K.fx = K.fy = f;
    K.cx = cx;
    K.cy = cy;
    std::vector<float> depth;
    renderer.RenderDepth(data.get(), X_BC, K, &depth);
    // The box top's left and right edges x = -0.05 and 0.15 at 0.9 m, on the middle row of the face.
    const double u0 = f * -0.05 / 0.9 + cx, u1 = f * 0.15 / 0.9 + cx;
    const int v = static_cast<int>(std::lround(f * -0.03 / 0.9 + cy));
    // Pixel centres at least 1/4 px inside or outside (an edge through a pixel centre is a tie).
    CHECK(depth[v * K.width + static_cast<int>(std::ceil(u0 + 0.25))] == Approx(0.9).margin(1e-4));
    CHECK(depth[v * K.width + static_cast<int>(std::floor(u0 - 0.25))] == Approx(1.0).margin(1e-4));
    CHECK(depth[v * K.width + static_cast<int>(std::floor(u1 - 0.25))] == Approx(0.9).margin(1e-4));
    CHECK(depth[v * K.width + static_cast<int>(std::ceil(u1 + 0.25))] == Approx(1.0).margin(1e-4));
  }
}

TEST_CASE("renderer: the label image marks each object with its id", "[sim][render]") {
  auto model = LoadInlineModel(kSceneXml);
  auto data = MakeData(model.get());
  OffscreenRenderer renderer(model.get());
  const CameraIntrinsics K;
  const Eigen::Isometry3d X_BC = renderer.CameraPose(*data);
  std::vector<std::int32_t> labels;
  renderer.RenderLabels(data.get(), X_BC, K, &labels);
  REQUIRE(labels.size() == 640u * 480u);
  const auto label_at = [&](const Eigen::Vector3d& p_B) {
    const Eigen::Vector3d p_C = X_BC.inverse() * p_B;
    const int u = Px(K.fx * p_C.x() / p_C.z() + K.cx), v = Px(K.fy * p_C.y() / p_C.z() + K.cy);
    return labels[v * K.width + u];
  };
  CHECK(label_at({0.05, 0.03, 0.1}) == 3);
  CHECK(label_at({-0.2, -0.15, 0.08}) == 7);
  CHECK(label_at({0.3, -0.3, 0.23}) == perception::kLabelRobot);
  CHECK(label_at({0.3, -0.2, 0.22}) == perception::kLabelRobot);  // child body of an arm link
  CHECK(label_at({-0.3, 0.3, 0.1}) == perception::kLabelBin);
  CHECK(label_at({0.3, 0.1, 0.0}) == perception::kLabelTable);
  CHECK(label_at({0.7, 0.6, -0.5}) == perception::kLabelNothing);  // the floor
  // Every label is one of the known ones, and the box covers as many pixels as in the depth image.
  int box_pixels = 0;
  int unknown = 0;
  for (std::int32_t l : labels) {
    unknown += !(l == 3 || l == 7 || (l <= perception::kLabelNothing && l >= perception::kLabelBin));
    box_pixels += l == 3;
  }
  CHECK(unknown == 0);
  CHECK(box_pixels == Approx(128 * 102).epsilon(0.02));
}

TEST_CASE("renderer: geom labels follow the naming contract", "[sim][render]") {
  auto model = LoadInlineModel(kSceneXml);
  const auto label = [&](const char* geom) { return GeomLabel(model.get(), mj_name2id(model.get(), mjOBJ_GEOM, geom)); };
  CHECK(label("floor") == perception::kLabelNothing);
  CHECK(label("table_top") == perception::kLabelTable);
  CHECK(label("bin_wall") == perception::kLabelBin);
  CHECK(label("object_3") == 3);
  CHECK(GeomLabel(model.get(), model->body_geomadr[mj_name2id(model.get(), mjOBJ_BODY, "object_7")]) == 7);
}

TEST_CASE("renderer: bad intrinsics and a missing camera are reported", "[sim][render]") {
  auto model = LoadInlineModel(kSceneXml);
  auto data = MakeData(model.get());
  RendererConfig config;
  config.camera_name = "no_such_camera";
  CHECK_THROWS_AS(OffscreenRenderer(model.get(), config), BadInput);
  config = RendererConfig();
  config.znear_m = -1;
  CHECK_THROWS_AS(OffscreenRenderer(model.get(), config), BadInput);
  OffscreenRenderer renderer(model.get());
  std::vector<float> depth;
  CameraIntrinsics K;
  K.fy = 600;  // non-square pixels cannot be rendered by mjr_render
  CHECK_THROWS_AS(renderer.RenderDepth(data.get(), renderer.CameraPose(*data), K, &depth), BadInput);
  K = CameraIntrinsics();
  K.width = 1280;  // larger than the off-screen buffer
  CHECK_THROWS_AS(renderer.RenderDepth(data.get(), renderer.CameraPose(*data), K, &depth), BadInput);
}

TEST_CASE("renderer: depth buffer precision bound, and measured on planes out to 3.9 m", "[sim][render]") {
  // With the default planes the 24-bit depth step stays far below the Kinect's 1/8-px disparity step
  // (z^2 / (8 f b): 2.9 mm at 1 m, 46 mm at 4 m).
  const RendererConfig c;
  CHECK(DepthStep(1.0, c.znear_m, c.zfar_m) < 2e-6);
  CHECK(DepthStep(4.0, c.znear_m, c.zfar_m) < 2e-5);
  CHECK(FovyDegrees(575.8157, 480) == Approx(45.25).margin(0.01));
  // Fronto-parallel planes: every pixel's depth within two buffer steps of the analytic distance.
  for (const double z : {1.0, 2.5, 3.9}) {
    CAPTURE(z);
    auto model = LoadInlineModel(std::string(R"(<mujoco><visual><global offwidth="640" offheight="480"/></visual>
      <worldbody><geom name="table_top" type="box" pos="0 0 -0.05" size="5 5 0.05"/>
      <camera name="kinect" pos="0 0 )") + std::to_string(z) + R"(" xyaxes="1 0 0 0 1 0"/></worldbody></mujoco>)");
    auto data = MakeData(model.get());
    OffscreenRenderer renderer(model.get());
    std::vector<float> depth;
    renderer.RenderDepth(data.get(), renderer.CameraPose(*data), CameraIntrinsics(), &depth);
    double worst = 0;
    for (float d : depth) worst = std::max(worst, std::abs(d - z));
    CHECK(worst <= 2 * DepthStep(z, c.znear_m, c.zfar_m) + 1e-7);
  }
}

}  // namespace
}  // namespace declutter::sim
