// Issue 9's end-to-end check: an episode through `declutter run --backend ros` against
// `declutter sim-bridge` (the simulated world behind the real robot's ROS interface) takes the same
// actions to the same outcome as the same episode on SimBackend (`declutter run --scene`). Both are
// the real CLI in child processes over this test process's rosmaster on loopback; the comparison
// reads the two recorded episode.json files. The scene, the executor configuration and the bridge
// on simulated time at real-time factor 1: ros_episode_util.h.

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <string>
#include <thread>

#include "../tools/declutter_cli.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "ros_episode_util.h"

using namespace declutter;

using test::Actions;
using test::kEpisodeExecutorConfig;
using test::kEpisodeScene;
using test::kEpisodeSeed;
using test::Quote;

TEST_CASE("An episode through --backend ros against sim-bridge takes the same actions to the same outcome as on "
          "SimBackend") {
  const test::TestMaster& master = test::TestMaster::Get();
  const std::string dir = master.dir();
  const std::string executor_config = dir + "/executor.json";
  WriteTextFile(executor_config, kEpisodeExecutorConfig);

  // 1. The episode on SimBackend.
  const std::string sim_out = dir + "/episode_sim";
  const testing::CliRun sim = testing::Declutter("run --scene " + Quote(DataPath(kEpisodeScene)) + " --seed " +
                                                 kEpisodeSeed + " --config " + Quote(executor_config) + " --out " +
                                                 Quote(sim_out));
  INFO(sim.output);
  REQUIRE(sim.exit_code == 0);
  const nlohmann::json a = LoadJsonFile(sim_out + "/episode.json");
  // What the scene is for: three grasps clear it (scenes/regression/separated.expect.json).
  REQUIRE(a.at("outcome") == "cleared");
  REQUIRE(Actions(a).size() == 3);
  CHECK(a.at("metrics").at("removed") == 3);

  // 2. The same episode over ROS: the same scene and seed in the bridge, one frame per sense(), at
  // real-time factor 1 on simulated time.
  const nlohmann::json b = test::SimTimeEpisode(1.0, "episode_ros");
  CHECK(b.value("backend", "") == "ros");

  // 3. The same episode: the same actions, step by step the same objects seen and the same plan, the
  // same outcome.
  CHECK(Actions(b) == Actions(a));
  CHECK(b.at("outcome") == a.at("outcome"));
  const auto& sa = a.at("steps");
  const auto& sb = b.at("steps");
  REQUIRE(sb.size() == sa.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    INFO("step " << i);
    CHECK(sb[i].value("action", "") == sa[i].value("action", ""));
    CHECK(sb[i].value("plan", nlohmann::json()) == sa[i].value("plan", nlohmann::json()));
    const auto& oa = sa[i].at("objects");
    const auto& ob = sb[i].at("objects");
    REQUIRE(ob.size() == oa.size());
    for (std::size_t k = 0; k < oa.size(); ++k) {
      // The same frame content: the bridge's k-th frame is SimBackend's k-th (same noise), of a world
      // that differs only by what happened while the robot side thinks (settling, on simulated time).
      CHECK(ob[k].at("id") == oa[k].at("id"));
      double d2 = 0.0;
      for (int c = 0; c < 3; ++c) d2 += std::pow(ob[k]["centroid_m"][c].get<double>() - oa[k]["centroid_m"][c].get<double>(), 2);
      // Measured: the same point counts and centroids within 0.05 mm. Another noise seed (the frames
      // of another episode) gives counts 1-3 % apart and centroids 0.3-0.6 mm apart.
      CHECK(std::sqrt(d2) < 0.25e-3);
      CHECK(std::abs(ob[k]["points"].get<int>() - oa[k]["points"].get<int>()) <= oa[k]["points"].get<int>() / 200);
    }
    if (sa[i].contains("execution")) CHECK(sb[i].at("execution").at("completed") == true);
  }
}

TEST_CASE("declutter run --backend ros stops with exit code 5 and records a backend failure when the master goes away") {
  test::TestMaster& master = test::TestMaster::Get();
  const std::string dir = master.dir();
  const std::string robot_config = dir + "/robot_kill.json";
  const control::RosBackendConfig defaults;
  WriteTextFile(robot_config, nlohmann::json{{"master_uri", master.uri()}, {"connect_timeout_s", 30.0}}.dump());
  test::BridgeProcess bridge(DataPath(kEpisodeScene), {"--seed", kEpisodeSeed, "--cloud-rate-hz", "0"});
  // Watch the arm's command topic: the master dies 0.3 s into the episode's first trajectory.
  std::atomic<int> commands{0};
  ros::NodeHandle nh;
  ros::CallbackQueue queue;
  nh.setCallbackQueue(&queue);
  ros::Subscriber watch = nh.subscribe<trajectory_msgs::JointTrajectory>(
      defaults.arm_command_topic, 10,
      boost::function<void(const trajectory_msgs::JointTrajectoryConstPtr&)>(
          [&](const trajectory_msgs::JointTrajectoryConstPtr&) { ++commands; }));
  ros::AsyncSpinner spinner(1, &queue);
  spinner.start();
  std::atomic<bool> killed{false};
  std::thread killer([&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (commands == 0 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (commands == 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    master.Kill();
    killed = true;
  });
  const std::string out = dir + "/episode_killed";
  const testing::CliRun run = testing::Declutter("run --backend ros --config " + Quote(robot_config) + " --out " + Quote(out));
  killer.join();
  spinner.stop();
  INFO(run.output);
  REQUIRE(killed);
  CHECK(run.exit_code == 5);
  CHECK_THAT(run.output, Catch::Contains("went away during a trajectory") && Catch::Contains("sent a hold"));
  const nlohmann::json e = LoadJsonFile(out + "/episode.json");
  CHECK(e.at("outcome") == "backend_failure");
  CHECK_THAT(e.at("metrics").value("error", ""), Catch::Contains("master") && Catch::Contains("hold"));
  CHECK(commands >= 1);
  master.Restart();
}
