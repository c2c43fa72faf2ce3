// Predicates from perception: rendered, noisy Kinect frames (MuJoCo + OSMesa + the Kinect noise
// model) through the tabletop pipeline into the symbolic state, compared with ground truth.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "common/gripper_dimensions.h"
#include "perception/tabletop.h"
#include "planning/symbolic_state.h"
#include "sim/ground_truth.h"
#include "sim/kinect.h"
#include "sim/world.h"

using namespace declutter;
using namespace declutter::planning;

namespace {

sim::SceneObject Box(int id, double x, double y, Eigen::Vector3d size, double bottom_z = 0.0) {
  sim::SceneObject o;
  o.id = ObjectId(id);
  o.size_m = size;
  o.position_m = Eigen::Vector3d(x, y, bottom_z + 0.5 * size.z());
  return o;
}

// The scene's tabletop as perception sees it, with object ids replaced by the scene ids of the true
// objects nearest to the segments (centroid on the table, height of the top), one to one
// (perception numbers its segments itself).
perception::TabletopScene Perceive(const sim::Scene& scene, std::uint64_t seed) {
  sim::SimWorld world(scene);
  world.Forward();
  sim::SyntheticKinect sensor(world.model(), sim::KinectConfig{}, seed);
  const perception::DepthFrame frame = sensor.Capture(world.data());
  perception::SegmentationResult r = perception::SegmentTabletop(frame, perception::SegmentationConfig{});
  REQUIRE(r.status == perception::PerceptionStatus::kOk);
  REQUIRE(r.scene.objects.size() == scene.objects.size());
  // Greedy one-to-one assignment, nearest pairs first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < r.scene.objects.size(); ++i)
    for (std::size_t j = 0; j < scene.objects.size(); ++j)
    {
      // Distance on the table plus the difference of the tops (stacked objects share x and y).
      double top = -1;
      for (const auto& p : r.scene.objects[i].points_B) top = std::max(top, p.z());
      const auto& t = scene.objects[j];
      const double true_top = t.position_m.z() + 0.5 * (t.shape == sim::ShapeType::kBox ? t.size_m.z() : t.height_m);
      pairs.emplace_back((r.scene.objects[i].centroid_B - t.position_m).head<2>().norm() + std::abs(top - true_top), i, j);
    }
  std::sort(pairs.begin(), pairs.end());
  std::set<std::size_t> used_i, used_j;
  for (const auto& [d, i, j] : pairs) {
    if (used_i.count(i) || used_j.count(j)) continue;
    used_i.insert(i), used_j.insert(j);
    r.scene.objects[i].id = scene.objects[j].id;
  }
  return r.scene;
}

sim::Scene MakeScene(std::vector<sim::SceneObject> objects) {
  sim::Scene s;
  s.name = "perception test";
  s.world = DefaultWorldSpec();
  s.objects = std::move(objects);
  return s;
}

std::set<GroundAtom> Atoms(const SymbolicState& st, const std::string& predicate) {
  std::set<GroundAtom> out;
  for (const auto& f : st.facts)
    if (f.atom.predicate == predicate) out.insert(f.atom);
  return out;
}

// block_dir facts as (blocker, pushed, push direction to the nearest 45 degrees): direction names
// depend on each object's axes, which noise may turn by a few degrees.
std::set<std::tuple<std::string, std::string, int>> Blocks(const SymbolicState& st) {
  std::set<std::tuple<std::string, std::string, int>> out;
  for (const auto& f : st.facts) {
    if (f.atom.predicate != "block_dir") continue;
    const auto& names = DirectionNames();
    const int k = static_cast<int>(std::find(names.begin(), names.end(), f.atom.args[2]) - names.begin());
    const Eigen::Vector3d d = st.FindObject(f.atom.args[1])->geometry.push[k].direction_B;
    const int compass = (static_cast<int>(std::lround(std::atan2(d.y(), d.x()) / (M_PI / 4))) + 8) % 8;
    out.insert({f.atom.args[0], f.atom.args[1], compass});
  }
  return out;
}

}  // namespace

TEST_CASE("Perception with noise: a box on a box gives the ground-truth on and block_grasp facts",
          "[planning][predicates][rendered]") {
  const sim::Scene scene = MakeScene({Box(0, 0.60, 0.0, {0.06, 0.06, 0.05}), Box(1, 0.60, 0.0, {0.04, 0.04, 0.04}, 0.05)});
  const GripperModel gripper(DefaultGripperDimensions());
  const SymbolicState truth = ComputeSymbolicState(sim::GroundTruthTabletopScene(scene), gripper, {});
  const SymbolicState seen = ComputeSymbolicState(Perceive(scene, 3), gripper, {});
  INFO("ground truth:\n" << FormatState(truth) << "perception:\n" << FormatState(seen));
  CHECK(seen.Holds({"on", {"o1", "o0"}}));
  CHECK(Atoms(seen, "on") == Atoms(truth, "on"));
  CHECK(seen.Holds({"block_grasp", {"o1", "o0"}}));
}

TEST_CASE("Perception with noise: two separated boxes block only each other's push towards the other",
          "[planning][predicates][rendered]") {
  const Eigen::Vector3d size(0.04, 0.06, 0.05);
  const sim::Scene scene = MakeScene({Box(0, 0.55, 0.0, size), Box(1, 0.55 + 0.04 + 0.16, 0.0, size)});
  PredicateConfig config;
  config.geometry.push_length_rule = PushLengthRule::kFixedMultiple;
  config.geometry.push_fixed_multiple = 5.0;
  const GripperModel gripper(DefaultGripperDimensions());
  const SymbolicState truth = ComputeSymbolicState(sim::GroundTruthTabletopScene(scene), gripper, config);
  const SymbolicState seen = ComputeSymbolicState(Perceive(scene, 5), gripper, config);
  INFO("ground truth:\n" << FormatState(truth) << "perception:\n" << FormatState(seen));
  CHECK(Blocks(seen) == Blocks(truth));
  CHECK(Blocks(truth).size() == 2);
  CHECK(Atoms(seen, "block_grasp").empty());
  CHECK(Atoms(seen, "on").empty());
}
