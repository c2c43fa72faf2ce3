// Conversions between declutter types and the drivers' ROS messages. No ROS master needed.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "common/error.h"
#include "common/rng.h"
#include "control/time_parameterization.h"
#include "control/ros/ros_config.h"
#include "control/ros/ros_messages.h"
#include "control/ros/trajectory_checks.h"

using namespace declutter;

namespace {

perception::DepthFrame RandomFrame(std::uint64_t seed, bool colour) {
  Rng rng(seed);
  perception::DepthFrame f;
  f.depth_m.resize(f.size());
  for (float& z : f.depth_m) z = rng.Bernoulli(0.1) ? NAN : static_cast<float>(rng.Uniform(0.5, 2.0));
  if (colour) {
    f.rgb.resize(3 * f.size());
    for (auto& c : f.rgb) c = static_cast<std::uint8_t>(rng.UniformInt(0, 255));
  }
  f.timestamp_s = 1234.5;
  return f;
}

bool SameDepth(float a, float b) { return (std::isnan(a) && std::isnan(b)) || std::abs(a - b) < 1e-6f; }

}  // namespace

TEST_CASE("An organized cloud converts back into the depth frame it was made from") {
  const perception::DepthFrame f = RandomFrame(1, true);
  const sensor_msgs::PointCloud2 cloud = control::CloudFromDepthFrame(f, "camera_rgb_optical_frame");
  CHECK(cloud.width == 640);
  CHECK(cloud.height == 480);
  const Eigen::Isometry3d X_BC = control::RosBackendConfig().X_BC();
  const perception::DepthFrame g = control::DepthFrameFromCloud(cloud, f.intrinsics, X_BC);
  REQUIRE(g.depth_m.size() == f.depth_m.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < f.size(); ++i) same += SameDepth(f.depth_m[i], g.depth_m[i]);
  CHECK(same == f.size());
  REQUIRE(g.rgb.size() == f.rgb.size());
  std::size_t same_colour = 0, valid = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (std::isnan(f.depth_m[i])) continue;  // no point, no colour
    ++valid;
    same_colour += f.rgb[3 * i] == g.rgb[3 * i] && f.rgb[3 * i + 1] == g.rgb[3 * i + 1] && f.rgb[3 * i + 2] == g.rgb[3 * i + 2];
  }
  CHECK(same_colour == valid);
  CHECK(g.timestamp_s == Approx(f.timestamp_s));
  CHECK(g.X_BC.isApprox(X_BC));
}

TEST_CASE("An unorganized cloud is projected through the intrinsics, nearest point per pixel") {
  const perception::DepthFrame f = RandomFrame(2, false);
  sensor_msgs::PointCloud2 cloud = control::CloudFromDepthFrame(f, "c");
  // Same points as one row (unorganized), plus a farther point behind pixel (100, 50).
  cloud.height = 1;
  cloud.width = 640 * 480 + 1;
  cloud.row_step = cloud.width * cloud.point_step;
  const float behind[3] = {static_cast<float>((100 - f.intrinsics.cx) * 5.0 / f.intrinsics.fx),
                           static_cast<float>((50 - f.intrinsics.cy) * 5.0 / f.intrinsics.fy), 5.0f};
  cloud.data.insert(cloud.data.end(), reinterpret_cast<const std::uint8_t*>(behind),
                    reinterpret_cast<const std::uint8_t*>(behind) + 12);
  const perception::DepthFrame g = control::DepthFrameFromCloud(cloud, f.intrinsics, Eigen::Isometry3d::Identity());
  std::size_t same = 0;
  for (std::size_t i = 0; i < f.size(); ++i) same += SameDepth(f.depth_m[i], g.depth_m[i]) ? 1 : 0;
  CHECK(same + (std::isnan(f.depth(100, 50)) ? 1 : 0) == f.size());
  if (!std::isnan(f.depth(100, 50))) CHECK(g.depth(100, 50) == Approx(f.depth(100, 50)));
  // A cloud without z is bad input.
  cloud.fields.pop_back();
  CHECK_THROWS_AS(control::DepthFrameFromCloud(cloud, f.intrinsics, Eigen::Isometry3d::Identity()), BadInput);
}

TEST_CASE("A 16UC1 or 32FC1 depth image with CameraInfo converts to a DepthFrame") {
  sensor_msgs::Image image;
  image.width = 4;
  image.height = 3;
  image.encoding = "16UC1";
  image.step = 8;
  image.data.assign(24, 0);
  const std::uint16_t mm = 1250;
  std::memcpy(&image.data[2 * (1 * 4 + 2)], &mm, 2);  // pixel (2, 1)
  sensor_msgs::CameraInfo info;
  info.width = 4;
  info.height = 3;
  info.K = {500.0, 0.0, 1.5, 0.0, 510.0, 1.0, 0.0, 0.0, 1.0};
  const perception::DepthFrame f = control::DepthFrameFromImage(image, info, Eigen::Isometry3d::Identity());
  CHECK(f.intrinsics.fx == 500.0);
  CHECK(f.intrinsics.fy == 510.0);
  CHECK(f.intrinsics.cx == 1.5);
  CHECK(f.depth(2, 1) == Approx(1.25f));
  CHECK(std::isnan(f.depth(0, 0)));
  image.encoding = "32FC1";
  image.step = 16;
  image.data.assign(48, 0);
  const float z = 0.8f;
  std::memcpy(&image.data[4 * (2 * 4 + 3)], &z, 4);
  const perception::DepthFrame g = control::DepthFrameFromImage(image, info, Eigen::Isometry3d::Identity());
  CHECK(g.depth(3, 2) == Approx(0.8f));
  image.encoding = "rgb8";
  CHECK_THROWS_WITH(control::DepthFrameFromImage(image, info, Eigen::Isometry3d::Identity()), Catch::Contains("encoding"));
}

TEST_CASE("Trajectory messages round-trip with the joints in any order") {
  const control::RosBackendConfig c;
  control::JointVector q1 = c.home_q();
  q1(0) = 0.5;
  const control::JointTrajectory t = control::MinimumJerkMove(c.home_q(), q1, 0.5, 4.0);
  trajectory_msgs::JointTrajectory msg = control::ToTrajectoryMsg(t, c.joint_names);
  CHECK(msg.header.stamp.isZero());
  // Reverse the joint order in the message.
  std::reverse(msg.joint_names.begin(), msg.joint_names.end());
  for (auto& p : msg.points) {
    std::reverse(p.positions.begin(), p.positions.end());
    std::reverse(p.velocities.begin(), p.velocities.end());
  }
  const control::JointTrajectory back = control::FromTrajectoryMsg(msg, c.joint_names, "msg");
  REQUIRE(back.size() == t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    CHECK(back.time_s[k] == Approx(t.time_s[k]));
    CHECK((back.position[k] - t.position[k]).norm() < 1e-12);
  }
  msg.joint_names[0] = "other";
  CHECK_THROWS_WITH(control::FromTrajectoryMsg(msg, c.joint_names, "msg"), Catch::Contains("wam_j7_joint"));

  sensor_msgs::JointState js;
  js.name = {"gripper_left_joint", "wam_j2_joint"};
  js.position = {0.01, -1.0};
  std::vector<double> p;
  CHECK(control::ExtractPositions(js, {"wam_j2_joint"}, &p));
  CHECK(p[0] == -1.0);
  CHECK_FALSE(control::ExtractPositions(js, c.joint_names, &p));
}
