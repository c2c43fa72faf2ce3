// The tabletop pipeline's stages one at a time (perception/tabletop_stages.h), on analytically
// ray-cast frames (tests/perception/synthetic_frame.h), and their composition against SegmentTabletop.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "perception/evaluation.h"
#include "perception/tabletop.h"
#include "perception/tabletop_stages.h"
#include "tests/perception/synthetic_frame.h"

using namespace declutter;
using namespace declutter::perception;
using declutter::testing::Box;
using declutter::testing::RayCastFrame;

namespace {

sim::Scene MakeScene(std::vector<sim::SceneObject> objects) {
  sim::Scene s;
  s.name = "stages";
  s.objects = std::move(objects);
  return s;
}

/// Stages 1-3 of a frame.
struct Early {
  std::vector<Eigen::Vector3f> points;
  std::vector<int> pixels;
  TablePlane table;
  std::vector<float> heights;
};

Early RunEarlyStages(const DepthFrame& frame, const SegmentationConfig& config) {
  Early e;
  FrameToPoints(frame, config, &e.points, &e.pixels);
  std::string why;
  const auto plane = FitTablePlane(e.points, frame.X_BC.translation(), config, &why);
  INFO(why);
  REQUIRE(plane);
  e.table = *plane;
  e.heights = PointHeights(e.points, e.table);
  return e;
}

}  // namespace

TEST_CASE("stage 1: the frame's valid pixels become points in B, in pixel order", "[perception][stages]") {
  const DepthFrame frame = RayCastFrame(MakeScene({Box(0, 0.6, 0.0, {0.06, 0.06, 0.06})}), std::nullopt);
  SegmentationConfig config;
  std::vector<Eigen::Vector3f> points;
  std::vector<int> pixels;
  FrameToPoints(frame, config, &points, &pixels);
  REQUIRE(points.size() == pixels.size());
  REQUIRE(!points.empty());
  CHECK(std::is_sorted(pixels.begin(), pixels.end()));
  std::size_t valid = 0;
  for (float z : frame.depth_m) valid += std::isfinite(z) && z >= config.min_range_m && z <= config.max_range_m;
  CHECK(points.size() == valid);
  // Each point is its pixel's depth back-projected and moved into B.
  for (std::size_t i = 0; i < points.size(); i += 997) {
    const int u = pixels[i] % frame.intrinsics.width, v = pixels[i] / frame.intrinsics.width;
    const Eigen::Vector3d p_B = frame.X_BC * frame.PointC(u, v, frame.depth_m[pixels[i]]);
    CHECK((points[i].cast<double>() - p_B).norm() < 1e-5);
  }
  // A voxel grid keeps fewer points, each the first of its voxel.
  config.input_voxel_m = 0.01;
  std::vector<Eigen::Vector3f> thinned;
  std::vector<int> thinned_pixels;
  FrameToPoints(frame, config, &thinned, &thinned_pixels);
  CHECK(thinned.size() < points.size() / 2);
  CHECK(std::is_sorted(thinned_pixels.begin(), thinned_pixels.end()));
}

TEST_CASE("stages 2-3: the table plane comes out level at z = 0, normal up, and heights are measured from it",
          "[perception][stages]") {
  const DepthFrame frame = RayCastFrame(MakeScene({Box(0, 0.6, 0.0, {0.06, 0.06, 0.06})}), 4);
  const SegmentationConfig config;
  const Early e = RunEarlyStages(frame, config);
  CHECK(e.table.normal_B.z() > 0.999);
  CHECK(std::abs(e.table.offset_m) < 0.003);
  REQUIRE(e.heights.size() == e.points.size());
  float top = 0;
  for (float h : e.heights) top = std::max(top, h);
  CHECK(top == Approx(0.06).margin(0.01));  // the box top
  // Points on a wall only: no plane within table_max_tilt_rad of horizontal.
  std::vector<Eigen::Vector3f> wall;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) wall.emplace_back(1.0f, 0.01f * i, 0.01f * j);
  std::string why;
  CHECK_FALSE(FitTablePlane(wall, Eigen::Vector3d(0, 0, 1), config, &why));
  CHECK(why.find("no plane within") != std::string::npos);
}

TEST_CASE("stage 4: the table outline is the table top's rectangle, counter-clockwise from above", "[perception][stages]") {
  const DepthFrame frame = RayCastFrame(MakeScene({}), std::nullopt);
  const SegmentationConfig config;
  const Early e = RunEarlyStages(frame, config);
  const std::vector<Eigen::Vector3f> outline = TableOutline(e.points, e.heights, e.pixels, frame.intrinsics, e.table, config);
  REQUIRE(outline.size() >= 4);
  const std::vector<Eigen::Vector3d> ccw = CounterClockwiseOutline(outline, e.table);
  REQUIRE(ccw.size() == outline.size());
  double area = 0;
  for (std::size_t i = 0; i < ccw.size(); ++i) area += ccw[i].cross(ccw[(i + 1) % ccw.size()]).z();
  CHECK(0.5 * area == Approx(0.8).margin(0.03));  // the 0.8 x 1.0 m table of models/world.json
  // Every vertex lies on the table plane, within the table's footprint.
  const TableSpec& t = MakeScene({}).world.table;
  for (const auto& p : ccw) {
    CHECK(std::abs(e.table.Height(p)) < 1e-4);
    CHECK(std::abs(p.x() - t.center_m.x()) <= 0.5 * t.size_m.x() + 0.01);
    CHECK(std::abs(p.y() - t.center_m.y()) <= 0.5 * t.size_m.y() + 0.01);
  }
}

TEST_CASE("stage 5: points above the table inside its outline are kept, the table and anything outside are not",
          "[perception][stages]") {
  const DepthFrame frame = RayCastFrame(MakeScene({Box(0, 0.6, 0.1, {0.08, 0.08, 0.05})}), std::nullopt);
  const SegmentationConfig config;
  const Early e = RunEarlyStages(frame, config);
  const auto outline = TableOutline(e.points, e.heights, e.pixels, frame.intrinsics, e.table, config);
  const std::vector<int> above = PointsAboveTable(e.points, e.heights, outline, frame.X_BC.translation(), config);
  REQUIRE(!above.empty());
  CHECK(std::is_sorted(above.begin(), above.end()));
  int box_pixels = 0;
  for (std::size_t i = 0; i < e.points.size(); ++i) box_pixels += frame.labels[e.pixels[i]] == 0;
  std::set<int> kept(above.begin(), above.end());
  for (int i : above) {
    CHECK(e.heights[i] >= config.min_object_height_m);
    CHECK(frame.labels[e.pixels[i]] == 0);  // only the box: no table, floor or bin point
  }
  // All of the box's points but its lowest band are kept.
  CHECK(static_cast<int>(above.size()) >= 0.85 * box_pixels);
  // A point above the table but outside its outline is not.
  std::vector<Eigen::Vector3f> points = e.points;
  std::vector<float> heights = e.heights;
  points.emplace_back(0.65f, 2.0f, 0.05f);  // 1.5 m beside the table, 5 cm up
  heights.push_back(0.05f);
  const std::vector<int> above2 = PointsAboveTable(points, heights, outline, frame.X_BC.translation(), config);
  CHECK(above2 == above);
}

TEST_CASE("stages 6-7: two separated boxes give two segments and two objects; the stages compose to SegmentTabletop",
          "[perception][stages]") {
  const DepthFrame frame =
      RayCastFrame(MakeScene({Box(0, 0.55, -0.12, {0.06, 0.06, 0.06}), Box(1, 0.7, 0.12, {0.05, 0.08, 0.09})}), 7);
  const SegmentationConfig config;
  const Early e = RunEarlyStages(frame, config);
  const auto outline = TableOutline(e.points, e.heights, e.pixels, frame.intrinsics, e.table, config);
  const std::vector<int> above = PointsAboveTable(e.points, e.heights, outline, frame.X_BC.translation(), config);
  const AboveTableSegments s = SegmentAboveTable(frame, e.points, e.heights, e.pixels, above, e.table, config);
  CHECK(s.num_supervoxels > 2);
  CHECK(s.flat_point.size() == above.size());
  int big = 0;
  for (const auto& [key, members] : s.segments) {
    CHECK(std::is_sorted(members.begin(), members.end()));
    if (key != 0 && static_cast<int>(members.size()) >= config.min_points_per_object) ++big;
  }
  CHECK(big == 2);

  SegmentationResult staged;
  staged.input_pixels = e.pixels;
  BuildObjects(frame, e.points, e.pixels, above, s.segments, e.table, config, &staged);
  REQUIRE(staged.scene.objects.size() == 2);

  const SegmentationResult whole = SegmentTabletop(frame, config);
  REQUIRE(whole.status == PerceptionStatus::kOk);
  REQUIRE(whole.scene.objects.size() == staged.scene.objects.size());
  CHECK(whole.num_supervoxels == s.num_supervoxels);
  CHECK(whole.num_lccp_segments == s.num_lccp_segments);
  CHECK(whole.object_pixels == staged.object_pixels);
  for (std::size_t i = 0; i < whole.scene.objects.size(); ++i) {
    CHECK(whole.scene.objects[i].points_B == staged.scene.objects[i].points_B);
    CHECK(whole.scene.objects[i].centroid_B == staged.scene.objects[i].centroid_B);
  }
  const SegmentationEvaluation ev = EvaluateSegmentation(frame, staged);
  CHECK(ev.found_objects == 2);
}

namespace {

/// Hand-made points above a level table at z = 0, each segment a block of `above` indices.
struct MadeSegments {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> heights;
  std::vector<char> flat;
  std::map<std::uint32_t, std::vector<int>> segments;

  // A flat top at height z over [x0, x0 + 0.05] x [0, 0.05], 10 x 10 points.
  void Top(std::uint32_t key, float x0, float z) {
    for (int i = 0; i < 10; ++i)
      for (int k = 0; k < 10; ++k) Add(key, {x0 + 0.05f * i / 9, 0.05f * k / 9, z}, 1);
  }
  // A vertical side face at x over y in [0.005, 0.045], at heights 0.01, 0.02, ..., z_top.
  void Side(std::uint32_t key, float x, float z_top) {
    for (int i = 0; i < 5; ++i)
      for (float z = 0.01f; z <= z_top + 1e-4f; z += 0.01f) Add(key, {x, 0.005f + 0.01f * i, z}, 0);
  }
  void Add(std::uint32_t key, const Eigen::Vector3f& p, char is_flat) {
    segments[key].push_back(static_cast<int>(points.size()));
    points.push_back(p);
    heights.push_back(p.z());
    flat.push_back(is_flat);
  }
};

}  // namespace

TEST_CASE("stage 6, side fragments: a side face joins the top it flanks, not a lower one or a distant one",
          "[perception][stages]") {
  MadeSegments m;
  m.Top(1, 0.0f, 0.10f);     // object A, top at 10 cm
  m.Side(2, 0.055f, 0.09f);  // A's side face, 5 mm outside its outline: a fragment of A
  m.Top(3, 0.20f, 0.05f);    // object B, top at 5 cm
  m.Side(4, 0.255f, 0.09f);  // beside B but reaching 4 cm above it: not B's
  m.Side(5, 0.50f, 0.05f);   // next to nothing
  m.Add(0, {0.6f, 0.6f, 0.02f}, 0);  // LCCP's unlabelled points stay where they are
  std::vector<int> above(m.points.size());
  for (std::size_t i = 0; i < above.size(); ++i) above[i] = static_cast<int>(i);
  TablePlane table;
  SegmentationConfig config;
  const auto before = m.segments;

  auto segments = m.segments;
  CHECK(MergeSideFragments(m.points, m.heights, above, m.flat, table, config, &segments) == 1);
  CHECK(segments.count(2) == 0);
  std::vector<int> a_and_side = before.at(1);
  a_and_side.insert(a_and_side.end(), before.at(2).begin(), before.at(2).end());
  CHECK(segments.at(1) == a_and_side);  // sorted: A's points came first
  for (std::uint32_t key : {0u, 3u, 4u, 5u}) CHECK(segments.at(key) == before.at(key));

  // With a band narrower than the face's distance from A's outline nothing merges.
  config.fragment_band_m = 0.004;
  segments = m.segments;
  CHECK(MergeSideFragments(m.points, m.heights, above, m.flat, table, config, &segments) == 0);
  CHECK(segments == before);
  // A face with flat points of its own is an object, not a fragment.
  config = SegmentationConfig{};
  std::vector<char> all_flat(m.flat.size(), 1);
  segments = m.segments;
  CHECK(MergeSideFragments(m.points, m.heights, above, all_flat, table, config, &segments) == 0);
}
