// Issue 22: sim-bridge as a ROS robot (robot_description, /tf, /tf_static, CameraInfo, /clock) and
// RosBackend's camera pose from tf2, against the real bridge on this test process's rosmaster.

#include <catch2/catch.hpp>

#include <rosgraph_msgs/Clock.h>
#include <tf2_msgs/TFMessage.h>
#include <urdf_parser/urdf_parser.h>

#include <atomic>
#include <cmath>
#include <map>
#include <set>

#include "common/paths.h"
#include "control/ros/ros_backend.h"
#include "ros_test_util.h"
#include "sim/offscreen_renderer.h"
#include "sim/scene_io.h"
#include "sim/world.h"

using namespace declutter;

namespace {

constexpr const char* kScene = "scenes/isolated_box.json";

control::RosBackendConfig TfConfig() {
  control::RosBackendConfig c = test::TestConfig();
  c.camera_pose_source = control::RosCameraPoseSource::kTf;
  c.connect_timeout_s = 30.0;  // the bridge compiles the world and starts OSMesa first
  c.sense_timeout_s = 10.0;
  return c;
}

/// The simulated Kinect's optical frame in B, from the simulated world itself.
Eigen::Isometry3d SimulatedCameraPose() {
  sim::SimWorld world(sim::LoadScene(DataPath(kScene)));
  world.Forward();
  const sim::OffscreenRenderer renderer(world.model());
  return renderer.CameraPose(*world.data());
}

}  // namespace

TEST_CASE("sim-bridge sets robot_description and publishes /tf_static, /tf and CameraInfo, and RosBackend takes the "
          "camera pose from tf") {
  const control::RosBackendConfig c = TfConfig();  // starts this process's master and node
  test::Collector<tf2_msgs::TFMessage> tf_static("/tf_static"), tf("/tf");
  test::Collector<sensor_msgs::CameraInfo> info(c.camera_info_topic);
  test::BridgeProcess bridge(DataPath(kScene));
  control::RosBackend backend(c);  // waits for the joint states, checks the camera frame in tf

  // robot_description: the WAM, the gripper and the camera, with the joint names of the configuration.
  std::string text;
  REQUIRE(ros::param::get("/robot_description", text));
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text);
  REQUIRE(urdf);
  for (const std::string& j : c.joint_names) CHECK(urdf->getJoint(j));
  for (const std::string& j : c.gripper_joint_names) CHECK(urdf->getJoint(j));
  CHECK(urdf->getLink("gripper_tcp"));
  CHECK(urdf->getLink(c.camera_frame));

  // /tf_static: the fixed joints, the camera among them; /tf: every moving joint's child link.
  REQUIRE(tf_static.WaitFor(1, 10.0));
  std::set<std::string> statics, moving;
  for (const auto& m : tf_static.msgs())
    for (const auto& t : m.transforms) statics.insert(t.header.frame_id + ">" + t.child_frame_id);
  CHECK(statics.count("base_link>" + c.camera_frame));
  CHECK(statics.count("tool_plate>gripper_palm"));
  CHECK(statics.count("gripper_palm>gripper_tcp"));
  REQUIRE(tf.WaitFor(5, 10.0));
  for (const auto& m : tf.msgs())
    for (const auto& t : m.transforms) moving.insert(t.child_frame_id);
  CHECK(moving.count("shoulder_yaw_link"));
  CHECK(moving.count("wrist_palm_link"));
  CHECK(moving.count("gripper_finger_left"));
  CHECK(moving.count("gripper_finger_right"));
  CHECK(moving.size() == 9);

  // CameraInfo names the cloud's frame and carries the simulated Kinect's intrinsics.
  REQUIRE(info.WaitFor(1, 10.0));
  const sensor_msgs::CameraInfo ci = info.msgs().back();
  CHECK(ci.header.frame_id == c.camera_frame);
  const perception::CameraIntrinsics k;
  CHECK(ci.width == static_cast<unsigned>(k.width));
  CHECK(ci.K[0] == Approx(k.fx));
  CHECK(ci.K[2] == Approx(k.cx));

  // The camera pose of a sensed frame is the simulated camera's, through tf, to 1e-6.
  const perception::DepthFrame f = backend.sense();
  const Eigen::Isometry3d X_sim = SimulatedCameraPose();
  INFO("tf: " << f.X_BC.translation().transpose() << "  sim: " << X_sim.translation().transpose());
  CHECK((f.X_BC.translation() - X_sim.translation()).norm() < 1e-6);
  CHECK(Eigen::AngleAxisd(f.X_BC.linear().transpose() * X_sim.linear()).angle() < 1e-6);
  CHECK(f.metadata.value("camera_pose_source", "") == "tf");
  CHECK(f.metadata.value("camera_frame", "") == c.camera_frame);
}

TEST_CASE("A camera frame that tf cannot place, or that is not the configured one, is refused before anything moves") {
  control::RosBackendConfig c = TfConfig();
  std::atomic<int> arm_commands{0}, gripper_commands{0};
  ros::NodeHandle nh;
  ros::CallbackQueue queue;
  nh.setCallbackQueue(&queue);
  auto count = [](std::atomic<int>* n) {
    return boost::function<void(const trajectory_msgs::JointTrajectoryConstPtr&)>(
        [n](const trajectory_msgs::JointTrajectoryConstPtr&) { ++*n; });
  };
  ros::Subscriber a = nh.subscribe<trajectory_msgs::JointTrajectory>(c.arm_command_topic, 10, count(&arm_commands));
  ros::Subscriber g = nh.subscribe<trajectory_msgs::JointTrajectory>(c.gripper_command_topic, 10, count(&gripper_commands));
  ros::AsyncSpinner spinner(1, &queue);
  spinner.start();
  // The driver publishes in a frame nobody has put into tf.
  test::BridgeProcess bridge(DataPath(kScene), {"--seed", "3", "--camera-frame", "kinect_depth_frame", "--tf", "off"});
  c.tf_timeout_s = 0.5;
  CHECK_THROWS_WITH(control::RosBackend(c), Catch::Contains("\"kinect_depth_frame\" is not known to tf") &&
                                                Catch::Contains("base_frame \"base_link\""));
  // The typed-in pose is for another frame than the driver's.
  c.camera_pose_source = control::RosCameraPoseSource::kConfig;
  CHECK_THROWS_WITH(control::RosBackend(c), Catch::Contains("publishes in frame \"kinect_depth_frame\"") &&
                                                Catch::Contains("camera_frame \"camera_rgb_optical_frame\""));
  // ... and with the matching name it starts.
  c.camera_frame = "kinect_depth_frame";
  control::RosBackend ok(c);
  CHECK((ok.joints() - c.home_q()).cwiseAbs().maxCoeff() < 0.05);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK(arm_commands == 0);
  CHECK(gripper_commands == 0);
  spinner.stop();
}

TEST_CASE("sim-bridge --sim-time publishes /clock at the real-time factor and as fast as it can") {
  test::TestMaster::Get();
  for (const double factor : {0.5, 0.0}) {
    INFO("real-time factor " << factor);
    test::Collector<rosgraph_msgs::Clock> clock("/clock");
    std::ostringstream f;
    f << factor;
    test::BridgeProcess bridge(DataPath(kScene), {"--sim-time", "--real-time-factor", f.str()});
    REQUIRE(clock.WaitFor(1, 30.0));
    const double sim0 = clock.msgs().back().clock.toSec();
    const auto wall0 = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    const double sim1 = clock.msgs().back().clock.toSec();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    bool use_sim_time = false;
    CHECK(ros::param::get("/use_sim_time", use_sim_time));
    CHECK(use_sim_time);
    const double rate = (sim1 - sim0) / wall;
    INFO("simulated seconds per wall-clock second: " << rate);
    if (factor > 0.0) {
      CHECK(rate == Approx(factor).margin(0.1));
    } else {
      CHECK(rate > 1.0);  // faster than real time (a settled one-box world steps at several times it)
    }
  }
  // The bridge removes the /use_sim_time it set when it stops.
  bool use_sim_time = false;
  CHECK_FALSE(ros::param::get("/use_sim_time", use_sim_time));
}
