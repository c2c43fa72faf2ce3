// DepthFrame -> point cloud, PCD, depth/RGB/label PNGs and frame.json.

#include <catch2/catch.hpp>

#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "common/error.h"
#include "perception/cloud.h"
#include "perception/frame_io.h"
#include "sim/kinect.h"
#include "tests/sim/inline_model.h"

namespace declutter::perception {
namespace {

/// A small frame with a rotated, translated camera and a few invalid pixels.
DepthFrame SmallFrame() {
  DepthFrame f;
  f.intrinsics.width = 8;
  f.intrinsics.height = 6;
  f.intrinsics.fx = f.intrinsics.fy = 10.0;
  f.intrinsics.cx = 3.5;
  f.intrinsics.cy = 2.0;
  f.depth_m.assign(f.size(), 1.5f);
  f.depth_m[3] = std::numeric_limits<float>::quiet_NaN();
  f.depth_m[17] = std::numeric_limits<float>::quiet_NaN();
  f.depth_m[20] = 2.25f;
  f.X_BC = Eigen::Translation3d(0.65, 0.0, 1.1) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
           Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  f.rgb.assign(3 * f.size(), 0);
  for (std::size_t i = 0; i < f.size(); ++i) f.rgb[3 * i] = static_cast<std::uint8_t>(i);
  return f;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("declutter_cloud_test_" + name)).string();
}

TEST_CASE("cloud: organised cloud in the base frame, NaNs kept", "[perception][cloud]") {
  const DepthFrame f = SmallFrame();
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ToPointCloud(f, {}, &cloud);
  REQUIRE(cloud.width == 8u);
  REQUIRE(cloud.height == 6u);
  CHECK(!cloud.is_dense);
  for (int v = 0; v < 6; ++v)
    for (int u = 0; u < 8; ++u) {
      const std::size_t i = v * 8 + u;
      const pcl::PointXYZ& p = cloud.at(u, v);
      if (std::isnan(f.depth_m[i])) {
        CHECK(std::isnan(p.x));
        continue;
      }
      const Eigen::Vector3d expected = f.X_BC * f.PointC(u, v, f.depth_m[i]);
      CHECK((p.getVector3fMap().cast<double>() - expected).norm() < 1e-6);
    }
}

TEST_CASE("cloud: unorganised cloud drops invalid pixels and keeps pixel indices", "[perception][cloud]") {
  const DepthFrame f = SmallFrame();
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  std::vector<int> index;
  CloudOptions options;
  options.organized = false;
  options.base_frame = false;
  ToPointCloud(f, options, &cloud, &index);
  REQUIRE(cloud.size() == f.size() - 2);
  REQUIRE(index.size() == cloud.size());
  CHECK(cloud.height == 1u);
  CHECK(cloud.is_dense);
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const int i = index[k];
    const int u = i % 8, v = i / 8;
    CHECK((cloud[k].getVector3fMap().cast<double>() - f.PointC(u, v, f.depth_m[i])).norm() < 1e-6);
    CHECK(cloud[k].r == f.rgb[3 * i]);
  }
  CHECK(index[3] == 4);  // pixel 3 was invalid
}

TEST_CASE("cloud: PCD written and read back", "[perception][cloud]") {
  const DepthFrame f = SmallFrame();
  pcl::PointCloud<pcl::PointXYZ> cloud, back;
  ToPointCloud(f, {}, &cloud);
  const std::string path = TempPath("a.pcd");
  WritePcd(path, cloud);
  REQUIRE(pcl::io::loadPCDFile(path, back) == 0);
  CHECK(back.width == cloud.width);
  CHECK(back.height == cloud.height);
  CHECK(back.at(2, 2).x == cloud.at(2, 2).x);
  CHECK(std::isnan(back[3].x));
  std::remove(path.c_str());
}

TEST_CASE("frame io: depth PNG in millimetres and frame.json round trip", "[perception][cloud]") {
  DepthFrame f = SmallFrame();
  f.depth_m[5] = 70.0f;  // beyond 65.535 m: invalid in the PNG
  f.timestamp_s = 1.25;
  f.metadata = {{"gl_renderer", "test"}};
  const std::vector<std::uint16_t> mm = DepthToMillimetres(f);
  CHECK(mm[0] == 1500);
  CHECK(mm[3] == 0);
  CHECK(mm[5] == 0);
  CHECK(mm[20] == 2250);
  const std::string png = TempPath("depth.png"), json = TempPath("frame.json");
  WriteDepthPng(png, f);
  WriteTextFile(json, FrameJson(f).dump(2));
  const DepthFrame back = ReadFrame(json, png);
  CHECK(back.intrinsics.cx == f.intrinsics.cx);
  CHECK(back.timestamp_s == 1.25);
  CHECK(back.X_BC.isApprox(f.X_BC, 1e-12));
  CHECK(back.metadata.at("gl_renderer") == "test");
  CHECK(back.depth_m[0] == Approx(1.5));
  CHECK(std::isnan(back.depth_m[3]));
  // Mismatched sizes are reported with both files.
  DepthFrame other = f;
  other.intrinsics.width = 4;
  other.depth_m.resize(other.size());
  WriteTextFile(json, FrameJson(other).dump());
  CHECK_THROWS_AS(ReadFrame(json, png), BadInput);
  std::remove(png.c_str());
  std::remove(json.c_str());
}

TEST_CASE("frame io: label colours are distinct", "[perception][cloud]") {
  std::vector<std::array<std::uint8_t, 3>> colours;
  for (int label = -4; label < 20; ++label) {
    std::array<std::uint8_t, 3> c;
    LabelColour(label, c.data());
    for (const auto& other : colours) CHECK(c != other);
    colours.push_back(c);
  }
  DepthFrame f = SmallFrame();
  CHECK_THROWS_AS(LabelImage(f), BadInput);  // no labels
  f.labels.assign(f.size(), kLabelTable);
  f.labels[7] = 3;
  const RgbImage image = LabelImage(f);
  std::uint8_t table[3], three[3];
  LabelColour(kLabelTable, table);
  LabelColour(3, three);
  CHECK(std::equal(table, table + 3, image.at(0, 0)));
  CHECK(std::equal(three, three + 3, image.at(7, 0)));
}

TEST_CASE("cloud: points of a rendered box top lie on the face within 1 mm", "[perception][cloud]") {
  // End to end: synthetic Kinect (noise off) -> cloud in the base frame.
  auto model = sim::testing::LoadInlineModel(R"(
    <mujoco><compiler angle="radian"/><visual><global offwidth="640" offheight="480"/></visual><worldbody>
      <geom name="table_top" type="box" pos="0.65 0 -0.02" size="0.4 0.5 0.02"/>
      <body name="object_2" pos="0.6 0.05 0.04" euler="0 0 0.4"><geom name="object_2" type="box" size="0.06 0.04 0.04"/></body>
      <camera name="kinect" pos="0.65 0 1.1" xyaxes="0 -1 0 1 0 0"/>
    </worldbody></mujoco>)");
  auto data = sim::testing::MakeData(model.get());
  sim::KinectConfig config;
  config.noise.enabled = false;
  sim::SyntheticKinect kinect(model.get(), config, 0);
  const DepthFrame f = kinect.Capture(data.get());
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ToPointCloud(f, {}, &cloud);
  // Box frame O: centre (0.6, 0.05, 0.04), yaw 0.4; half sizes 0.06, 0.04, 0.04; top face at z = 0.08.
  const Eigen::Isometry3d X_BO = Eigen::Translation3d(0.6, 0.05, 0.04) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
  int on_top = 0;
  double worst = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (f.labels[i] != 2) continue;
    const Eigen::Vector3d p_O = X_BO.inverse() * cloud[i].getVector3fMap().cast<double>();
    if (std::abs(p_O.x()) > 0.055 || std::abs(p_O.y()) > 0.035) continue;  // inner part of the top face
    ++on_top;
    worst = std::max(worst, std::abs(p_O.z() - 0.04));
  }
  CHECK(on_top > 1000);
  CHECK(worst < 1e-3);
}

}  // namespace
}  // namespace declutter::perception
