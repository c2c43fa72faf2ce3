// Issue 22: declutter as a ROS package: ROS remapping arguments and /rosout for its nodes, and
// `roslaunch declutter sim.launch` (bridge, robot_state_publisher, executor) running an episode.

#include <catch2/catch.hpp>

#include <rosgraph_msgs/Log.h>
#include <tf2_msgs/TFMessage.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <atomic>
#include <filesystem>
#include <set>

#include "../tools/declutter_cli.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "control/ros/ros_backend.h"
#include "ros_episode_util.h"

using namespace declutter;


TEST_CASE("sim-bridge takes ROS remapping arguments (__name, topics) and logs to /rosout") {
  test::TestMaster::Get();
  test::Collector<rosgraph_msgs::Log> rosout("/rosout");
  control::RosBackendConfig c = test::TestConfig();
  c.connect_timeout_s = 30.0;
  c.joint_states_topic = "/wam/joint_states";
  test::BridgeProcess bridge(DataPath("scenes/isolated_box.json"),
                             {"--seed", "3", "__name:=other_bridge", "/joint_states:=/wam/joint_states"});
  // The joint states come on the remapped topic (RosBackend waits for them), and the node has the new name.
  control::RosBackend backend(c);
  CHECK((backend.joints() - c.home_q()).cwiseAbs().maxCoeff() < 0.05);
  ros::V_string nodes;
  REQUIRE(ros::master::getNodes(nodes));
  CHECK(std::count(nodes.begin(), nodes.end(), "/other_bridge") == 1);
  CHECK(std::count(nodes.begin(), nodes.end(), "/declutter_sim_bridge") == 0);
  // Its log lines reach /rosout under its name. Not only the start line: roscpp latches only the
  // last /rosout line, and twice under load no line of the bridge arrived within 10 s (cause not
  // pinned down). So the test makes the bridge log while it waits: every 0.5 s an arm command with an
  // unknown joint, which the bridge rejects with a warning (bounded: 30 s).
  ros::NodeHandle nh;
  ros::Publisher bad_command = nh.advertise<trajectory_msgs::JointTrajectory>(c.arm_command_topic, 1);
  trajectory_msgs::JointTrajectory unknown;
  unknown.joint_names = {"no_such_joint"};
  unknown.points.resize(1);
  unknown.points[0].positions = {0.0};
  unknown.points[0].time_from_start = ros::Duration(1.0);
  bool logged = false;
  std::set<std::string> names;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  auto next_command = std::chrono::steady_clock::now();
  while (!logged && std::chrono::steady_clock::now() < deadline) {
    if (std::chrono::steady_clock::now() >= next_command) {
      bad_command.publish(unknown);
      next_command += std::chrono::milliseconds(500);
    }
    for (const auto& m : rosout.msgs()) {
      names.insert(m.name);
      if (m.name == "/other_bridge" && m.msg.rfind("sim-bridge: ", 0) == 0) logged = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::string seen;
  for (const auto& n : names) seen += " " + n;
  INFO("/rosout lines came from:" << seen << "; bridge log: " << testing::Slurp(test::TestMaster::Get().dir() + "/sim_bridge.log"));
  CHECK(logged);
  // A malformed one is bad input.
  const testing::CliRun bad = testing::Declutter("sim-bridge --scene " + DataPath("scenes/isolated_box.json") + " :=x");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.output, Catch::Contains("expected NAME:=VALUE"));
}

TEST_CASE("roslaunch declutter sim.launch starts the bridge, robot_state_publisher and the executor, which clears "
          "the table") {
  const test::TestMaster& master = test::TestMaster::Get();
  const std::string roslaunch = control::FindOnPath("roslaunch");
  if (roslaunch.empty()) {
    WARN("roslaunch is not installed (Debian's python3-roslaunch): skipped");
    return;
  }
  const std::string dir = master.dir();
  const std::string source = std::filesystem::path(DataPath("package.xml")).parent_path().string();
  ::setenv("ROS_PACKAGE_PATH", source.c_str(), 1);
  const std::string executor_config = dir + "/launch_executor.json";
  WriteTextFile(executor_config, test::kEpisodeExecutorConfig);
  const std::string out = dir + "/episode_launch";
  test::Collector<tf2_msgs::TFMessage> tf("/tf");
  const pid_t pid = control::SpawnProcess(
      {roslaunch, "declutter", "sim.launch", "declutter:=" + std::string(DECLUTTER_BINARY_DIR) + "/declutter",
       // Real-time factor 1: at 2 a loaded machine's command latency, doubled in simulated seconds, once
       // tripped RosBackend's path tolerance on the way home (the bridge starts a trajectory on receipt).
       "scene:=" + DataPath(test::kEpisodeScene), std::string("seed:=") + test::kEpisodeSeed, "real_time_factor:=1",
       "executor_config:=" + executor_config, "out:=" + out},
      dir + "/roslaunch.log");
  // The executor is required: the launch ends with its episode (bounded: SIGKILL after 150 s).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(150);
  while (::waitpid(pid, nullptr, WNOHANG) != pid && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(pid, SIGINT);
  control::ReapProcess(pid, 20.0);
  ros::param::del("/use_sim_time");
  INFO("roslaunch log: " << testing::Slurp(dir + "/roslaunch.log"));
  REQUIRE(std::filesystem::exists(out + "/episode.json"));
  const nlohmann::json e = LoadJsonFile(out + "/episode.json");
  CHECK(e.at("outcome") == "cleared");
  // /tf came from robot_state_publisher (the launch runs the bridge with --tf off): the moving joints'
  // links, named as in the robot description.
  std::set<std::string> children;
  for (const auto& m : tf.msgs())
    for (const auto& t : m.transforms) children.insert(t.child_frame_id);
  CHECK(children.count("wrist_palm_link"));
  CHECK(children.count("gripper_finger_left"));
}
