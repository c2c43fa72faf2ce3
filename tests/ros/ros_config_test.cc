// RosBackendConfig: defaults agree with the project's model files; malformed files are rejected with
// the field named (also by `declutter run --backend ros`). No ROS master needed.

#include <catch2/catch.hpp>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "common/world_spec.h"
#include "control/ros/ros_config.h"
#include "../tools/declutter_cli.h"
#include "tests/common/config_walk.h"

using namespace declutter;
using declutter::control::RosBackendConfig;

namespace {

std::string RejectionOf(const std::string& json_text) {
  try {
    ConfigFromJson<control::RosBackendConfig>(ParseJson(json_text, "test.json"), "test.json");
  } catch (const BadInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("RosBackendConfig defaults match the URDF limits and the world file's home pose and camera") {
  const RosBackendConfig c;
  REQUIRE_NOTHROW(ValidateConfig(c, "RosBackendConfig"));
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(DataPath("models/wam.urdf"));
  REQUIRE(urdf);
  for (int j = 0; j < control::kNumJoints; ++j) {
    const auto joint = urdf->getJoint("wam_j" + std::to_string(j + 1));
    REQUIRE(joint);
    CHECK(c.joint_lower_rad[j] == Approx(joint->limits->lower));
    CHECK(c.joint_upper_rad[j] == Approx(joint->limits->upper));
    CHECK(c.velocity_limit_rad_per_s[j] == Approx(joint->limits->velocity));
  }
  const WorldSpec w = DefaultWorldSpec();
  for (int j = 0; j < control::kNumJoints; ++j) CHECK(c.home_q_rad[j] == Approx(w.home_q_rad[j]));
  // The camera: optical centre at the mount, z along the viewing direction, image up (-y_C) = image_up.
  const Eigen::Isometry3d X_BC = c.X_BC();
  CHECK((X_BC.translation() - w.camera.position_m).norm() < 1e-9);
  const Eigen::Vector3d forward = (w.camera.look_at_m - w.camera.position_m).normalized();
  CHECK((X_BC.linear().col(2) - forward).norm() < 1e-6);
  CHECK((-X_BC.linear().col(1) - w.camera.image_up_m.normalized()).norm() < 1e-6);
}

TEST_CASE("The shipped example configuration control/ros/wam_ros.json holds exactly the defaults") {
  const RosBackendConfig c = LoadConfigFile<control::RosBackendConfig>(DataPath("control/ros/wam_ros.json"));
  CHECK(ConfigToJson(c) == ConfigToJson(RosBackendConfig()));
}

TEST_CASE("RosBackendConfig round-trips through JSON") {
  RosBackendConfig c;
  c.arm_command_topic = "/wam/arm_controller/command";
  c.goal_tolerance_rad = 0.01;
  c.depth_source = control::RosDepthSource::kImage;
  c.intrinsics.fx = 525.0;
  c.camera_pose_source = control::RosCameraPoseSource::kConfig;
  c.camera_frame = "kinect_rgb_optical_frame";
  const RosBackendConfig d = ConfigFromJson<control::RosBackendConfig>(ConfigToJson(c), "roundtrip");
  CHECK(ConfigToJson(d) == ConfigToJson(c));
  CHECK(d.arm_command_topic == "/wam/arm_controller/command");
  CHECK(d.depth_source == control::RosDepthSource::kImage);
  CHECK(d.camera_pose_source == control::RosCameraPoseSource::kConfig);
  CHECK(d.camera_frame == "kinect_rgb_optical_frame");
}

TEST_CASE("Malformed RosBackend configurations are rejected with the field named") {
  CHECK_THAT(RejectionOf(R"({"goal_tolerance_rad": -0.1})"), Catch::Contains("test.json: $.goal_tolerance_rad"));
  CHECK_THAT(RejectionOf(R"({"goal_tolerance_rad": "small"})"), Catch::Contains("$.goal_tolerance_rad"));
  CHECK_THAT(RejectionOf(R"({"joint_names": ["a", "b"]})"), Catch::Contains("$.joint_names: must have 7 entries"));
  CHECK_THAT(RejectionOf(R"({"joint_names": ["a", "b", "c", "d", "e", "f", 7]})"), Catch::Contains("$.joint_names[6]"));
  CHECK_THAT(RejectionOf(R"({"joint_names": ["a", "b", "c", "d", "e", "f", "a"]})"),
             Catch::Contains("$.joint_names[6]: duplicate"));
  CHECK_THAT(RejectionOf(R"({"home_q_rad": [0, 0, 0, 3.5, 0, 0, 0]})"), Catch::Contains("$.home_q_rad[3]: outside"));
  CHECK_THAT(RejectionOf(R"({"velocity_limit_rad_per_s": [2, 2, 2, 0, 2, 2, 2]})"),
             Catch::Contains("$.velocity_limit_rad_per_s[3]"));
  CHECK_THAT(RejectionOf(R"({"arm_command_topic": "/arm controller"})"), Catch::Contains("$.arm_command_topic"));
  CHECK_THAT(RejectionOf(R"({"depth_source": "sonar"})"), Catch::Contains("$.depth_source"));
  CHECK_THAT(RejectionOf(R"({"camera_quaternion_wxyz": [1, 1, 0, 0]})"), Catch::Contains("$.camera_quaternion_wxyz"));
  CHECK_THAT(RejectionOf(R"({"intrinsics": {"fx": 525, "fz": 1}})"), Catch::Contains("intrinsics.fz"));
  CHECK_THAT(RejectionOf(R"({"gripper_close_positions": [0]})"), Catch::Contains("$.gripper_close_positions"));
  CHECK_THAT(RejectionOf(R"({"joint_state_timout_s": 1})"), Catch::Contains("joint_state_timout_s"));
  CHECK_THAT(RejectionOf(R"({"master_uri": "127.0.0.1:11311"})"), Catch::Contains("$.master_uri"));
  CHECK_THAT(RejectionOf(R"([1, 2])"), Catch::Contains("test.json"));
  CHECK_THAT(RejectionOf(R"({"camera_pose_source": "guess"})"), Catch::Contains("$.camera_pose_source"));
  CHECK_THAT(RejectionOf(R"({"camera_frame": "base_link"})"), Catch::Contains("$.camera_frame: must differ"));
  CHECK_THAT(RejectionOf(R"({"base_frame": ""})"), Catch::Contains("$.base_frame"));
  CHECK_THAT(RejectionOf(R"({"tf_timeout_s": 0})"), Catch::Contains("$.tf_timeout_s"));
  CHECK_THAT(RejectionOf(R"({"markers_topic": "/my markers"})"), Catch::Contains("$.markers_topic"));
  CHECK(RejectionOf(R"({"markers_topic": "", "camera_pose_source": "config"})").empty());
  CHECK(RejectionOf(R"({"goal_tolerance_rad": 0.01, "_comment": "fine"})").empty());
}

TEST_CASE("RosBackendConfig writes its defaults, reads them back, and rejects bad fields by JSON path") {
  testing::Walk<RosBackendConfig>("ros backend");
}

TEST_CASE("declutter run --backend ros rejects a malformed robot configuration naming the field, before connecting") {
  const std::string path = testing::Tmp("bad_robot.json");
  WriteTextFile(path, R"({"joint_state_timeout_s": -1})");
  for (const char* option : {"--config", "--ros-config"}) {
    const testing::CliRun r = testing::Declutter(std::string("run --backend ros ") + option + " " + path);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Catch::Contains("bad_robot.json") && Catch::Contains("$.joint_state_timeout_s"));
  }
  const testing::CliRun both = testing::Declutter("run --backend ros --config " + path + " --ros-config " + path);
  CHECK(both.exit_code == 2);
  CHECK_THAT(both.output, Catch::Contains("give one of them"));
  const testing::CliRun none = testing::Declutter("run --backend ros");
  CHECK(none.exit_code == 2);
  CHECK_THAT(none.output, Catch::Contains("--config FILE"));
  const testing::CliRun bag_sim = testing::Declutter("run --scene x.json --bag e.bag");
  CHECK(bag_sim.exit_code == 2);
  CHECK_THAT(bag_sim.output, Catch::Contains("--bag") && Catch::Contains("--backend ros"));
  const testing::CliRun ros_arg_sim = testing::Declutter("run --scene x.json __name:=other");
  CHECK(ros_arg_sim.exit_code == 2);
  CHECK_THAT(ros_arg_sim.output, Catch::Contains("ROS argument"));
  const testing::CliRun seeded = testing::Declutter("run --backend ros --config " + path + " --seed 3");
  CHECK(seeded.exit_code == 2);
  CHECK_THAT(seeded.output, Catch::Contains("sim-bridge"));
}

TEST_CASE("perceive and predicates --bag refuse a missing or foreign bag and bag options without --bag") {
  const testing::CliRun missing = testing::Declutter("perceive --bag /nonexistent/e.bag --out " + testing::Tmp("pb"));
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.output, Catch::Contains("/nonexistent/e.bag: no such bag file"));
  const std::string not_a_bag = testing::Tmp("not_a.bag");
  WriteTextFile(not_a_bag, "this is text, not a bag\n");
  const testing::CliRun foreign = testing::Declutter("predicates --bag " + not_a_bag + " --out " + testing::Tmp("pp"));
  CHECK(foreign.exit_code == 2);
  CHECK_THAT(foreign.output, Catch::Contains("rosbag cannot read it"));
  const testing::CliRun frame = testing::Declutter("perceive scenes/isolated_box.json --frame 2 --out " + testing::Tmp("pf"));
  CHECK(frame.exit_code == 2);
  CHECK_THAT(frame.output, Catch::Contains("--frame reads a bag"));
  const testing::CliRun both = testing::Declutter("perceive scenes/isolated_box.json --bag x.bag --out " + testing::Tmp("pf"));
  CHECK(both.exit_code == 2);
}
