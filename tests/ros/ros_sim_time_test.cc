// Issue 22: episodes through `declutter run --backend ros` against `declutter sim-bridge --sim-time`:
// the per-step RViz markers, a recorded bag, and the same actions at 2x and 0.5x real time. (Not at
// factor 0: there the commands' latency, multiplied by the speed-up, can exceed RosBackend's path
// tolerance on a loaded machine; README "Running on the real robot".) The real CLI in child
// processes over this test process's rosmaster; the checks read the recorded episode.json.

#include <catch2/catch.hpp>

#include <visualization_msgs/MarkerArray.h>

#include <map>
#include <set>
#include <sstream>

#include "../tools/declutter_cli.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "perception/frame_io.h"
#include "ros_episode_util.h"

using namespace declutter;

using test::Actions;
using test::Quote;
using test::SimTimeEpisode;

TEST_CASE("declutter run --backend ros publishes a MarkerArray per step with the step's segment, grasp and push ids "
          "and the chosen action") {
  test::TestMaster::Get();
  const control::RosBackendConfig defaults;
  test::Collector<visualization_msgs::MarkerArray> collector(defaults.markers_topic);
  const nlohmann::json e = SimTimeEpisode(2.0, "episode_markers");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::vector<visualization_msgs::MarkerArray> arrays = collector.msgs();
  REQUIRE(e.at("outcome") == "cleared");
  // One array per step that had a symbolic state (every step but the last, which saw a clear table).
  std::vector<nlohmann::json> steps;
  for (const auto& s : e.at("steps"))
    if (s.contains("action")) steps.push_back(s);
  REQUIRE(steps.size() == 3);
  REQUIRE(arrays.size() == steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    INFO("step " << i);
    const auto& markers = arrays[i].markers;
    REQUIRE(!markers.empty());
    CHECK(markers[0].action == visualization_msgs::Marker::DELETEALL);
    std::set<int> expected;
    for (const auto& o : steps[i].at("objects")) expected.insert(o.at("id").get<int>());
    std::map<std::string, std::set<int>> ids;
    std::string chosen;
    for (const auto& m : markers) {
      if (m.action != visualization_msgs::Marker::ADD) continue;
      CHECK(m.header.frame_id == defaults.base_frame);
      ids[m.ns].insert(m.id);
      if (m.ns == "segments") {  // each id in its label-image colour
        std::uint8_t rgb[3];
        perception::LabelColour(m.id, rgb);
        CHECK(m.color.r == Approx(rgb[0] / 255.0));
        CHECK(m.color.g == Approx(rgb[1] / 255.0));
        CHECK(m.color.b == Approx(rgb[2] / 255.0));
      }
      if (m.ns == "chosen" && m.id == 0) chosen = m.text;
    }
    CHECK(ids["segments"] == expected);
    CHECK(ids["labels"] == expected);
    CHECK(ids["grasps"] == expected);
    std::set<int> pushes;
    for (int id : expected)
      for (int k = 0; k < 4; ++k) pushes.insert(4 * id + k);
    CHECK(ids["pushes"] == pushes);
    CHECK(ids["push_lengths"] == pushes);
    CHECK(chosen == steps[i].at("action").get<std::string>());
    CHECK(ids["chosen"] == std::set<int>{0, 1});
  }
}

TEST_CASE("On simulated time at 2x and at 0.5x real time the episode takes the same actions") {
  // The first two of the episode's three grasps (the 0.5x run takes twice the simulated time in wall-clock
  // time: the action budget keeps the test near 45 s); exit code 4: the action budget ended it.
  const nlohmann::json fast = SimTimeEpisode(2.0, "episode_rtf2", nullptr, " --max-actions 2", 4);
  const nlohmann::json slow = SimTimeEpisode(0.5, "episode_rtf05", nullptr, " --max-actions 2", 4);
  CHECK(fast.at("outcome") == "action_budget");
  CHECK(Actions(fast).size() == 2);
  CHECK(Actions(slow) == Actions(fast));
  CHECK(slow.at("outcome") == fast.at("outcome"));
  const auto& sa = fast.at("steps");
  const auto& sb = slow.at("steps");
  REQUIRE(sa.size() == sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    INFO("step " << i);
    CHECK(sb[i].value("plan", nlohmann::json()) == sa[i].value("plan", nlohmann::json()));
    REQUIRE(sb[i].at("objects").size() == sa[i].at("objects").size());
    for (std::size_t k = 0; k < sa[i].at("objects").size(); ++k)
      CHECK(sb[i]["objects"][k].at("id") == sa[i]["objects"][k].at("id"));
    if (!sa[i].contains("execution")) continue;
    // The motions ran on simulated time: the backend's durations are the same simulated seconds,
    // while the wall-clock time the executor measured differs by the factors' ratio, 4.
    CHECK(sb[i]["execution"].at("completed") == true);
    const double sim_a = sa[i]["execution"].at("duration_s").get<double>();
    const double sim_b = sb[i]["execution"].at("duration_s").get<double>();
    CHECK(sim_b == Approx(sim_a).epsilon(0.05));
    CHECK(sb[i].at("execution_s").get<double>() / sa[i].at("execution_s").get<double>() == Approx(4.0).epsilon(0.25));
  }
}

TEST_CASE("A bag recorded during an episode re-perceives offline to the same segmentation") {
  const std::string dir = test::TestMaster::Get().dir();
  const std::string bag = dir + "/episode.bag";
  const nlohmann::json e = SimTimeEpisode(2.0, "episode_bag", nullptr, " --bag " + Quote(bag));
  REQUIRE(e.at("outcome") == "cleared");
  CHECK(e.value("bag", "") == bag);
  // Offline: `declutter perceive --bag` segments every frame the executor perceived.
  const std::string out = dir + "/bag_perceive";
  const testing::CliRun p = testing::Declutter("perceive --bag " + Quote(bag) + " --out " + Quote(out));
  INFO(p.output);
  REQUIRE(p.exit_code == 0);
  const auto& steps = e.at("steps");
  const nlohmann::json frames = LoadJsonFile(out + "/frames.json");
  REQUIRE(frames.size() == steps.size());  // one frame per step (the last saw the clear table)
  for (std::size_t k = 0; k < steps.size(); ++k) {
    INFO("step " << k);
    const nlohmann::json r = LoadJsonFile(out + "/frame_" + std::to_string(k) + "/report.json");
    const auto& seg = r.at("segmentation").at("objects");
    const auto& live = steps[k].at("objects");
    REQUIRE(seg.size() == live.size());
    // The tracker renames objects; match by centroid: the same points, the same centroid.
    for (const auto& o : live) {
      double best = 1e9;
      int points = -1;
      for (const auto& s : seg) {
        double d2 = 0.0;
        for (int c = 0; c < 3; ++c) d2 += std::pow(s["centroid_m"][c].get<double>() - o["centroid_m"][c].get<double>(), 2);
        if (std::sqrt(d2) < best) best = std::sqrt(d2), points = s.at("num_points").get<int>();
      }
      CHECK(best < 1e-9);
      CHECK(points == o.at("points").get<int>());
    }
  }
  // predicates reads the same frames.
  const testing::CliRun q = testing::Declutter("predicates --bag " + Quote(bag) + " --frame 0 --out " + Quote(dir + "/bag_pred"));
  INFO(q.output);
  CHECK(q.exit_code == 0);
  CHECK_THAT(q.output, Catch::Contains("perception: frame 0 of") && Catch::Contains("3 objects"));
}
