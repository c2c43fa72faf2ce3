// Two depth-path episodes of the same scene, run one after the other in one process (the second
// after a different heap history), give identical records (issue 16: no re-exec, no reliance on
// address-space layout).

#include <catch2/catch.hpp>

#include <memory>
#include <string>
#include <vector>

#include "common/rng.h"
#include "common/world_spec.h"
#include "control/executor.h"
#include "control/kinematics.h"
#include "sim/kinect.h"
#include "sim/scene_generator.h"
#include "sim/sim_backend.h"
#include "sim/sim_ground_truth.h"
#include "sim/world.h"

using namespace declutter;

namespace {

/// The record without what depends on the machine's speed (times) rather than on the episode.
nlohmann::json WithoutTimes(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      const bool timing = k.find("time") != std::string::npos || (k.size() > 2 && k.compare(k.size() - 2, 2, "_s") == 0) ||
                          (k.size() > 3 && k.compare(k.size() - 3, 3, "_ms") == 0);
      if (!timing) out[k] = WithoutTimes(it.value());
    }
    return out;
  }
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : j) out.push_back(WithoutTimes(v));
    return out;
  }
  return j;
}

nlohmann::json RunDepthEpisode(const sim::Scene& scene, std::uint64_t seed) {
  sim::SimWorld world(scene);
  sim::KinectConfig kinect_config;
  sim::SyntheticKinect kinect(world.model(), kinect_config, seed);
  sim::SimBackend backend(&world, {}, [&](sim::SimWorld& w) { return kinect.Capture(w.data()); });
  sim::SimGroundTruth truth(&world);
  const control::Kinematics kinematics;
  control::ExecutorConfig config;  // depth perception, built-in A*
  config.max_actions = 6;
  control::Executor executor(&backend, &truth, &kinematics, scene.world, config);
  control::EpisodeRecord record;
  executor.Run(&record);
  return WithoutTimes(record.ToJson());
}

}  // namespace

TEST_CASE("two depth-path episodes in one process give identical records", "[control][determinism]") {
  sim::GeneratorConfig gen;
  gen.num_objects = 4;
  const sim::Scene scene = sim::GenerateScene(gen, 21, DefaultWorldSpec()).scene;
  const nlohmann::json first = RunDepthEpisode(scene, 21);
  REQUIRE(first.at("steps").size() >= 2);
  // A different heap history: blocks of varying sizes allocated in varying order, a third kept.
  std::vector<std::unique_ptr<char[]>> keep;
  Rng rng(99);
  for (int i = 0; i < 5000; ++i) {
    auto block = std::make_unique<char[]>(16 + static_cast<std::size_t>(rng.Uniform(0, i % 11 == 0 ? 100000 : 2000)));
    block[0] = 1;
    if (i % 3 == 0) keep.push_back(std::move(block));
  }
  const nlohmann::json second = RunDepthEpisode(scene, 21);
  CHECK(first.at("outcome") == second.at("outcome"));
  REQUIRE(first.at("steps").size() == second.at("steps").size());
  for (std::size_t i = 0; i < first.at("steps").size(); ++i) {
    INFO("step " << i);
    CHECK(first["steps"][i] == second["steps"][i]);
  }
  CHECK(first.at("metrics") == second.at("metrics"));
  CHECK(first == second);
}
