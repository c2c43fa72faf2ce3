// Episode images drawn with cairo: one colour per tracked id in the camera panel (segments blended
// over the rendered Kinect RGB) and in the top view of the symbolic state; sizes as asked.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/canvas.h"
#include "common/gripper_dimensions.h"
#include "perception/segmentation_report.h"
#include "perception/tabletop.h"
#include "planning/state_drawing.h"
#include "planning/symbolic_state.h"
#include "sim/kinect.h"
#include "sim/world.h"

using namespace declutter;

namespace {

sim::SceneObject Box(int id, double x, double y, Eigen::Vector3d size, Eigen::Vector4d rgba) {
  sim::SceneObject o;
  o.id = ObjectId(id);
  o.size_m = size;
  o.position_m = Eigen::Vector3d(x, y, 0.5 * size.z());
  o.rgba = rgba;
  return o;
}

double Dist(const std::uint8_t* p, const Eigen::Vector3d& c) {
  return (Eigen::Vector3d(p[0], p[1], p[2]) - c).norm();
}

// The palette entry (0..11) nearest to `pixel` once each entry is blended as `blend(entry)`.
template <typename Blend>
int NearestPaletteIndex(const std::uint8_t* pixel, Blend blend) {
  int best = -1;
  double best_d = 1e9;
  for (int k = 0; k < 12; ++k) {
    const double d = Dist(pixel, blend(IdColor(k)));
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

Eigen::Vector3d Rgb(Color c) { return {double(c.r), double(c.g), double(c.b)}; }

}  // namespace

TEST_CASE("camera panel and top view give each tracked id the same colour", "[planning][images]") {
  // Three separated boxes in one grey, so the blend over the RGB image is known.
  sim::Scene scene;
  scene.name = "palette";
  const Eigen::Vector4d grey(0.5, 0.5, 0.5, 1.0);
  scene.objects = {Box(0, 0.55, -0.15, {0.06, 0.06, 0.08}, grey), Box(1, 0.60, 0.02, {0.05, 0.08, 0.06}, grey),
                   Box(2, 0.70, 0.18, {0.07, 0.05, 0.10}, grey)};
  sim::SimWorld world(scene);
  world.Forward();
  sim::SyntheticKinect kinect(world.model(), sim::KinectConfig{}, 7);
  const perception::DepthFrame frame = kinect.Capture(world.data());
  REQUIRE(frame.rgb.size() == frame.size() * 3);
  perception::SegmentationResult seg = perception::SegmentTabletop(frame, perception::SegmentationConfig{});
  REQUIRE(seg.status == perception::PerceptionStatus::kOk);
  REQUIRE(seg.scene.objects.size() == 3);
  // Tracked ids as the executor gives them: not 0..n-1, and not in segment order.
  perception::TabletopScene tracked = seg.scene;
  const int ids[3] = {7, 3, 10};
  for (std::size_t i = 0; i < 3; ++i) tracked.objects[i].id = ObjectId(ids[i]);
  const planning::GripperModel gripper(DefaultGripperDimensions());
  const planning::SymbolicState state = planning::ComputeSymbolicState(tracked, gripper, planning::PredicateConfig{});

  Canvas canvas = Canvas::Raster(960, 330);
  const perception::CameraPanelMap cam = perception::DrawCameraPanel(frame, &seg, tracked, &canvas, 8, 40, 400, 284);
  const planning::TopViewMap top = planning::DrawStateTopView(tracked, state, gripper, &canvas, 416, 40, 284, 284);
  const RgbImage image = canvas.ToRgbImage();
  REQUIRE(image.width == 960);
  REQUIRE(image.height == 330);
  // The crop is zoomed in on the table (the old panel was the whole 640 x 480 frame at 0.5x).
  CHECK(cam.scale > 0.7);

  const planning::TableFrame table(tracked.table);
  for (std::size_t i = 0; i < 3; ++i) {
    const int id = ids[i];
    const int expected = id % 12;
    // Camera panel: every segment pixel away from the label (the id is printed at the segment's
    // mean pixel), classified to the nearest blended palette colour.
    std::map<int, int> camera_votes;
    Eigen::Vector2d mean(0, 0);
    for (int px : seg.object_pixels[i]) mean += Eigen::Vector2d(px % frame.intrinsics.width, px / frame.intrinsics.width);
    mean /= static_cast<double>(seg.object_pixels[i].size());
    for (int px : seg.object_pixels[i]) {
      const Eigen::Vector2d uv(px % frame.intrinsics.width, px / frame.intrinsics.width);
      if ((uv - mean).norm() < 14) continue;
      const Eigen::Vector2d q = cam.ToCanvas(uv);
      const std::uint8_t* p = image.at(static_cast<int>(q.x()), static_cast<int>(q.y()));
      const std::uint8_t* raw = &frame.rgb[3 * static_cast<std::size_t>(px)];
      const Eigen::Vector3d under(raw[0], raw[1], raw[2]);
      ++camera_votes[NearestPaletteIndex(p, [&](Color c) -> Eigen::Vector3d { return 0.4 * under + 0.6 * Rgb(c); })];
    }
    // Top view: points of the footprint between its centre and its corners (off the label).
    std::map<int, int> top_votes;
    const auto& so = state.objects[i];
    REQUIRE(so.id.value() == id);
    const Eigen::Vector2d c2 = table.To2d(so.geometry.frame.center_B);
    for (const auto& v : so.geometry.frame.footprint) {
      for (double t : {0.55, 0.65, 0.75}) {
        const Eigen::Vector2d q = top.ToCanvas(c2 + t * (v - c2));
        const std::uint8_t* p = image.at(static_cast<int>(q.x()), static_cast<int>(q.y()));
        const Eigen::Vector3d under(232, 232, 232);  // the table's fill
        ++top_votes[NearestPaletteIndex(p, [&](Color c) -> Eigen::Vector3d { return 0.15 * under + 0.85 * Rgb(c); })];
      }
    }
    auto winner = [](const std::map<int, int>& votes) {
      int best = -1, n = -1;
      for (const auto& [k, c] : votes)
        if (c > n) n = c, best = k;
      return best;
    };
    INFO("object o" << id);
    REQUIRE_FALSE(camera_votes.empty());
    CHECK(winner(camera_votes) == expected);
    CHECK(winner(top_votes) == expected);
  }
}

TEST_CASE("the top view is the size asked and also an SVG", "[planning][images]") {
  sim::Scene scene;
  scene.objects = {Box(0, 0.6, 0.0, {0.06, 0.06, 0.08}, {0.8, 0.2, 0.2, 1})};
  sim::SimWorld world(scene);
  world.Forward();
  sim::SyntheticKinect kinect(world.model(), sim::KinectConfig{}, 3);
  const perception::SegmentationResult seg = perception::SegmentTabletop(kinect.Capture(world.data()), {});
  REQUIRE(seg.status == perception::PerceptionStatus::kOk);
  const planning::GripperModel gripper(DefaultGripperDimensions());
  const planning::SymbolicState state = planning::ComputeSymbolicState(seg.scene, gripper, planning::PredicateConfig{});
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{284, 284}, {500, 300}}) {
    const RgbImage im = planning::DrawStateTopView(seg.scene, state, gripper, w, h);
    CHECK(im.width == w);
    CHECK(im.height == h);
  }
  const std::string path = (std::filesystem::temp_directory_path() / "declutter_top_view_test.svg").string();
  {
    Canvas svg = Canvas::Svg(path, 400, 400);
    planning::DrawStateTopView(seg.scene, state, gripper, &svg, 0, 0, 400, 400);
    svg.Finish();
  }
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text.find("<svg") != std::string::npos);
  CHECK(text.find("width=\"400pt\"") != std::string::npos);
  CHECK(text.size() > 2000);  // vector paths and glyphs, not an empty page
  std::filesystem::remove(path);
}

TEST_CASE("canvas text is drawn antialiased in DejaVu at the size asked", "[common][images]") {
  Canvas c = Canvas::Raster(200, 40);
  c.Text(4, 4, "grasp o4", 16, colors::kBlack);
  const RgbImage im = c.ToRgbImage();
  int dark = 0, grey = 0;
  for (int v = 0; v < im.height; ++v)
    for (int u = 0; u < im.width; ++u) {
      const int g = im.at(u, v)[0];
      dark += g < 64;
      grey += g >= 64 && g < 224;  // antialiased edge pixels
    }
  CHECK(dark > 40);
  CHECK(grey > 20);
  // Lower case is narrower than upper case in a proportional font; the width scales with the size.
  CHECK(c.TextWidth("o4", 16) < c.TextWidth("O4", 16));
  CHECK(c.TextWidth("grasp o4", 32) == Approx(2 * c.TextWidth("grasp o4", 16)).epsilon(0.1));
  CHECK(IdColor(3).r == IdColor(15).r);
  CHECK(IdColor(3).g == IdColor(15).g);
}
