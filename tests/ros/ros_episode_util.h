#pragma once
// Episode helpers for tests/ros/: `declutter run --backend ros` against a `declutter sim-bridge` child
// process on simulated time, over this test process's rosmaster (ros_test_util.h), and the recorded
// episode.json read back.
//
// The scene is scenes/regression/separated.json: three objects far apart, so the segmentation is
// unambiguous and the episode is three grasps. The motions run at higher speed limits than the
// defaults (still under RosBackend's 2 rad/s velocity limits) so that an episode takes ~30 s of
// simulated time. The bridge runs on simulated time (--sim-time): on a loaded machine the simulation
// then slows down with the wall clock instead of slipping behind the commands, which on wall-clock
// time made the ROS episode differ from the SimBackend one.

#include <catch2/catch.hpp>

#include <rosgraph_msgs/Clock.h>

#include <atomic>
#include <sstream>
#include <string>
#include <vector>

#include "../tools/declutter_cli.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "ros_test_util.h"

namespace declutter::test {

inline constexpr const char* kEpisodeScene = "scenes/regression/separated.json";
inline constexpr const char* kEpisodeSeed = "3";
inline constexpr const char* kEpisodeExecutorConfig =
    R"({"motion": {"joint_velocity_rad_per_s": 1.8, "joint_acceleration_rad_per_s2": 5.0,
                   "cartesian_speed_m_per_s": 0.15, "lift_speed_m_per_s": 0.3}})";

/// `s` in single quotes, for a shell command line.
inline std::string Quote(const std::string& s) { return "'" + s + "'"; }

/// The executed actions of a recorded episode, in order.
inline std::vector<std::string> Actions(const nlohmann::json& episode) {
  std::vector<std::string> actions;
  for (const auto& step : episode.at("steps"))
    if (step.contains("action")) actions.push_back(step.at("action").get<std::string>());
  return actions;
}

/// Waits (at most `timeout_s`) until a message arrives on /clock: the bridge has set /use_sim_time
/// by then, so a node started afterwards runs on simulated time.
inline bool WaitForClock(double timeout_s) {
  ros::NodeHandle nh;
  ros::CallbackQueue queue;
  nh.setCallbackQueue(&queue);
  std::atomic<bool> got{false};
  ros::Subscriber sub = nh.subscribe<rosgraph_msgs::Clock>(
      "/clock", 1, boost::function<void(const rosgraph_msgs::ClockConstPtr&)>([&](const rosgraph_msgs::ClockConstPtr&) { got = true; }));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!got && std::chrono::steady_clock::now() < deadline) queue.callAvailable(ros::WallDuration(0.05));
  return got;
}

/// One episode of kEpisodeScene (seed kEpisodeSeed) over ROS with the bridge on simulated time at
/// real-time `factor`, recorded in the test directory's `name`; `extra` is appended to `declutter run`.
/// Checks the exit code; returns the record (and the run's output in `output`).
inline nlohmann::json SimTimeEpisode(double factor, const std::string& name, std::string* output = nullptr,
                                     const std::string& extra = "", int expected_exit_code = 0) {
  const TestMaster& master = TestMaster::Get();
  const std::string dir = master.dir();
  const std::string executor_config = dir + "/executor.json";
  WriteTextFile(executor_config, kEpisodeExecutorConfig);
  // The robot: the built-in WAM defaults (which sim-bridge speaks), this test's master, and time for
  // the bridge to compile its world before the first joint state.
  const std::string robot_config = dir + "/robot.json";
  WriteTextFile(robot_config, nlohmann::json{{"master_uri", master.uri()}, {"connect_timeout_s", 30.0}}.dump());
  std::ostringstream f;
  f << factor;
  const std::string out = dir + "/" + name;
  testing::CliRun run;
  {
    BridgeProcess bridge(DataPath(kEpisodeScene), {"--seed", kEpisodeSeed, "--cloud-rate-hz", "0", "--sim-time",
                                                   "--real-time-factor", f.str()});
    REQUIRE(WaitForClock(30.0));
    run = testing::Declutter("run --backend ros --config " + Quote(robot_config) + " --executor-config " +
                             Quote(executor_config) + " --out " + Quote(out) + extra);
  }
  INFO(run.output);
  INFO("bridge log: " << testing::Slurp(dir + "/sim_bridge.log"));
  CHECK(run.exit_code == expected_exit_code);
  if (output) *output = run.output;
  return LoadJsonFile(out + "/episode.json");
}

}  // namespace declutter::test
