// Footprints (the oriented boxes handed to the predicates and to grasp planning) against the truth:
// the footprint evaluation on hand-made boxes, and the edge filter and side-point snapping on frames
// of the real synthetic Kinect (MuJoCo + OSMesa, noise on, fixed seeds).

#include <catch2/catch.hpp>

#include <cmath>

#include "common/paths.h"
#include "common/world_spec.h"
#include "perception/evaluation.h"
#include "perception/polygon_2d.h"
#include "perception/tabletop.h"
#include "sim/ground_truth.h"
#include "sim/scene_generator.h"
#include "sim/scene_io.h"
#include "sim/kinect.h"
#include "sim/world.h"
#include "tests/perception/synthetic_frame.h"

using namespace declutter;
using namespace declutter::perception;
using declutter::testing::Box;
using declutter::testing::Cylinder;

namespace {

TabletopObject BoxObject(int id, const Eigen::Vector3d& center, double yaw_rad, const Eigen::Vector3d& extents) {
  TabletopObject o;
  o.id = ObjectId(id);
  o.box.center_B = center;
  o.box.axes_B = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  o.box.extents_m = extents;
  return o;
}

ObjectMatch Match(int id, int segment, bool matched) {
  ObjectMatch m;
  m.true_id = ObjectId(id);
  m.true_points = 100;
  m.best_segment = segment;
  m.iou = matched ? 0.9 : 0.3;
  m.matched = matched;
  return m;
}

}  // namespace

TEST_CASE("Footprint evaluation: size, yaw and centre errors of the matched objects", "[perception]") {
  TabletopScene truth, estimated;
  truth.objects = {BoxObject(0, {0.5, 0.0, 0.03}, 0.3, {0.10, 0.05, 0.06}),
                   BoxObject(1, {0.6, 0.2, 0.03}, 0.0, {0.05, 0.05, 0.06}),
                   BoxObject(2, {0.7, -0.2, 0.03}, 0.0, {0.08, 0.04, 0.06})};
  // Segment 0 is object 1 (a square: its yaw means nothing), segment 1 object 0 (turned by 0.05 rad,
  // axis 0 flipped, which is the same line); object 2 is not matched.
  estimated.objects = {BoxObject(0, {0.603, 0.204, 0.03}, 0.7, {0.056, 0.052, 0.06}),
                       BoxObject(1, {0.5, 0.0, 0.03}, 0.35 + M_PI, {0.108, 0.047, 0.06}),
                       BoxObject(2, {0.7, -0.2, 0.03}, 0.0, {0.08, 0.04, 0.06})};
  SegmentationEvaluation e;
  e.objects = {Match(0, 1, true), Match(1, 0, true), Match(2, 2, false)};
  const std::vector<FootprintError> f = EvaluateFootprints(e, estimated, truth);
  REQUIRE(f.size() == 2);
  CHECK(f[0].true_id == ObjectId(0));
  CHECK(f[0].segment == 1);
  CHECK(f[0].length_error_m == Approx(0.008));
  CHECK(f[0].width_error_m == Approx(-0.003));
  CHECK(f[0].yaw_defined);
  CHECK(f[0].yaw_error_rad == Approx(0.05));
  CHECK(f[0].center_error_m == Approx(0.0).margin(1e-12));
  CHECK(f[1].true_id == ObjectId(1));
  CHECK_FALSE(f[1].yaw_defined);
  CHECK(f[1].yaw_error_rad == 0.0);
  CHECK(f[1].length_error_m == Approx(0.006));
  CHECK(f[1].width_error_m == Approx(0.002));
  CHECK(f[1].center_error_m == Approx(0.005));
  // A best segment that is not an object of the estimated scene is a caller mistake.
  e.objects[0].best_segment = 7;
  CHECK_THROWS_AS(EvaluateFootprints(e, estimated, truth), BadInput);
}

TEST_CASE("Polygon: closest boundary point", "[perception]") {
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  CHECK(ClosestBoundaryPoint(square, {2.0, 0.5}).isApprox(Eigen::Vector2d(1.0, 0.5)));
  CHECK(ClosestBoundaryPoint(square, {0.5, 0.1}).isApprox(Eigen::Vector2d(0.5, 0.0)));
  CHECK(ClosestBoundaryPoint(square, {-1.0, -1.0}).isApprox(Eigen::Vector2d(0.0, 0.0)));
  CHECK(DistanceToBoundary(square, {0.5, 0.5}) == Approx(0.5));
  CHECK_THROWS_AS(ClosestBoundaryPoint({}, {0.0, 0.0}), BadInput);
}

namespace {

struct RenderedFootprints {
  std::vector<FootprintError> errors;
  int true_objects = 0;
  SegmentationResult result;
};

RenderedFootprints SegmentRendered(const std::vector<sim::SceneObject>& objects, std::uint64_t seed,
                                   const SegmentationConfig& config) {
  sim::Scene scene;
  scene.name = "footprint test";
  scene.world = DefaultWorldSpec();
  scene.objects = objects;
  sim::SimWorld world(scene);
  world.Forward();
  sim::SyntheticKinect sensor(world.model(), sim::KinectConfig{}, seed);
  const DepthFrame frame = sensor.Capture(world.data());
  RenderedFootprints out;
  out.result = SegmentTabletop(frame, config);
  REQUIRE(out.result.status == PerceptionStatus::kOk);
  const SegmentationEvaluation e = EvaluateSegmentation(frame, out.result);
  out.true_objects = e.true_objects;
  out.errors = EvaluateFootprints(e, out.result.scene, sim::GroundTruthTabletopScene(scene));
  return out;
}

double MeanAbsSizeError(const std::vector<FootprintError>& errors) {
  double sum = 0;
  for (const FootprintError& f : errors) sum += std::abs(f.length_error_m) + std::abs(f.width_error_m);
  return errors.empty() ? 0.0 : sum / (2.0 * errors.size());
}

// Boxes and a cylinder off the optical axis, so that the camera sees their sides, some in the
// projector's shadow.
const std::vector<sim::SceneObject> kFootprintScene = {
    Box(0, 0.45, -0.25, {0.10, 0.05, 0.12}, 0.4), Box(1, 0.80, 0.25, {0.06, 0.045, 0.08}, -0.3),
    Box(2, 0.50, 0.22, {0.12, 0.08, 0.05}, 1.1), Cylinder(3, 0.85, -0.20, 0.035, 0.10)};

}  // namespace

TEST_CASE("Rendered: footprints within 4 mm of the true boxes", "[perception][rendered]") {
  const RenderedFootprints r = SegmentRendered(kFootprintScene, 11, SegmentationConfig{});
  REQUIRE(r.true_objects == 4);
  REQUIRE(r.errors.size() == 4);
  CHECK(r.result.num_edge_points_removed > 0);
  CHECK(r.result.num_side_points_snapped > 0);
  for (const FootprintError& f : r.errors) {
    INFO("object " << f.true_id << ": length error " << f.length_error_m << " m, width error " << f.width_error_m
                   << " m, yaw error " << f.yaw_error_rad << " rad");
    CHECK(std::abs(f.length_error_m) <= 0.004);
    CHECK(std::abs(f.width_error_m) <= 0.004);
    if (f.yaw_defined) CHECK(f.yaw_error_rad <= 0.05);
  }
}

TEST_CASE("Rendered: without the edge filter and side-point snapping the footprints are wider", "[perception][rendered]") {
  SegmentationConfig raw;
  raw.clean_edges = false;
  raw.snap_side_points = false;
  const RenderedFootprints with = SegmentRendered(kFootprintScene, 11, SegmentationConfig{});
  const RenderedFootprints without = SegmentRendered(kFootprintScene, 11, raw);
  REQUIRE(without.errors.size() == 4);
  CHECK(without.result.num_edge_points_removed == 0);
  CHECK(without.result.num_side_points_snapped == 0);
  double mean_signed = 0;
  for (const FootprintError& f : without.errors) mean_signed += 0.5 * (f.length_error_m + f.width_error_m) / 4.0;
  INFO("mean |size error| with " << MeanAbsSizeError(with.errors) << " m, without " << MeanAbsSizeError(without.errors)
                                 << " m; mean signed error without " << mean_signed << " m");
  CHECK(mean_signed > 0.004);  // the raw footprints are inflated by several millimetres
  CHECK(MeanAbsSizeError(with.errors) < MeanAbsSizeError(without.errors) - 0.002);
}

TEST_CASE("Segmentation config: the edge, side-point and gap fields load and name bad values", "[perception]") {
  const SegmentationConfig c = ConfigFromJson<SegmentationConfig>(
      nlohmann::json{{"clean_edges", false}, {"top_band_m", 0.02}, {"top_gap_m", 0.008}, {"top_gap_min_pixels", 3}}, "c.json");
  CHECK_FALSE(c.clean_edges);
  CHECK(c.snap_side_points);  // default kept
  CHECK(c.top_band_m == 0.02);
  CHECK(c.top_gap_m == 0.008);
  CHECK(c.top_gap_min_pixels == 3);
  CHECK(ConfigFromJson<SegmentationConfig>(ConfigToJson(c), "round trip").top_gap_min_pixels == 3);
  CHECK_THROWS_WITH(ConfigFromJson<SegmentationConfig>(nlohmann::json{{"edge_min_same_share", 1.5}}, "c.json"),
                    Catch::Contains("c.json: $.edge_min_same_share"));
  CHECK_THROWS_WITH(ConfigFromJson<SegmentationConfig>(nlohmann::json{{"footprint_min_top_share", -0.1}}, "c.json"),
                    Catch::Contains("footprint_min_top_share"));
  CHECK_THROWS_WITH(ConfigFromJson<SegmentationConfig>(nlohmann::json{{"top_gap_m", -0.001}}, "c.json"), Catch::Contains("top_gap_m"));
  CHECK_THROWS_WITH(ConfigFromJson<SegmentationConfig>(nlohmann::json{{"top_gap_min_pixels", 0}}, "c.json"),
                    Catch::Contains("top_gap_min_pixels"));
}

TEST_CASE("Rendered: boxes of one height side by side across a narrow gap are two objects", "[perception][rendered]") {
  // LCCP joins the two tops across the 6 mm gap (convex-connected through the side face seen in the
  // gap); the image shows the gap, and the tops are split there.
  for (const std::uint64_t seed : {21u, 22u}) {
    INFO("seed " << seed);
    const std::vector<sim::SceneObject> objects = {Box(0, 0.48, 0.20, {0.08, 0.06, 0.10}, 0.2),
                                                   Box(1, 0.48 + 0.086 * std::cos(0.2), 0.20 + 0.086 * std::sin(0.2), {0.08, 0.06, 0.10}, 0.2)};
    const RenderedFootprints r = SegmentRendered(objects, seed, SegmentationConfig{});
    CHECK(r.true_objects == 2);
    INFO("lccp segments " << r.result.num_lccp_segments << ", split " << r.result.num_split_segments << ", fragments merged "
                          << r.result.num_merged_fragments << ", dropped " << r.result.dropped.size());
    CHECK(r.result.scene.objects.size() == 2);
    CHECK(r.errors.size() == 2);  // both matched with IoU >= 0.7
  }
}

TEST_CASE("Rendered: a top split by the box standing across it is one object", "[perception][rendered]") {
  // The upper box spans the lower one's width, so the lower top is seen as two pieces, which LCCP
  // returns as two segments; the line between them crosses the upper box and no gap.
  const std::vector<sim::SceneObject> objects = {Box(0, 0.55, 0.12, {0.16, 0.08, 0.05}, 0.3),
                                                 Box(1, 0.55, 0.12, {0.04, 0.08, 0.06}, 0.3, 0.05)};
  for (const std::uint64_t seed : {31u, 32u}) {
    INFO("seed " << seed);
    const RenderedFootprints r = SegmentRendered(objects, seed, SegmentationConfig{});
    INFO("lccp segments " << r.result.num_lccp_segments << ", split " << r.result.num_split_segments << ", joined pieces "
                          << r.result.num_joined_top_pieces << ", fragments merged " << r.result.num_merged_fragments);
    CHECK(r.true_objects == 2);
    CHECK(r.result.scene.objects.size() == 2);
    CHECK(r.errors.size() == 2);
  }
}

TEST_CASE("Rendered: ledges of boxes under boxes of nearly their size split the stacks (a generated scene)", "[perception][rendered]") {
  // Scene 35 of `declutter bench perception --seed 1` as the generator made it before issue 15 (9
  // objects, stacks among them; kept as a file, since the generator's sizes have changed since). The
  // visible rim of a lower box is too narrow for a flat supervoxel; found in the image as a ledge, it
  // is a top, and the segment holding the stack is split between the two tops.
  const std::vector<sim::SceneObject> objects = sim::LoadScene(DataPath("tests/perception/data/ledge_stacks_scene.json")).objects;
  const std::uint64_t noise_seed = 1294689203150832878ull;
  SegmentationConfig no_ledges;
  no_ledges.find_ledges = false;
  const RenderedFootprints with = SegmentRendered(objects, noise_seed, SegmentationConfig{});
  const RenderedFootprints without = SegmentRendered(objects, noise_seed, no_ledges);
  INFO("ledges " << with.result.num_ledges << "; matched " << with.errors.size() << " with, " << without.errors.size()
                 << " without, of " << with.true_objects);
  CHECK(with.result.num_ledges >= 1);
  CHECK(static_cast<int>(with.errors.size()) == with.true_objects);
  // When the test was written this scene lost objects without the ledges; today's segmentation keeps
  // them apart either way, so only "not worse without" is checked here.
  CHECK(without.errors.size() <= with.errors.size());
}
