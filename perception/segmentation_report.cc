#include "perception/segmentation_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/json_reader.h"

namespace declutter::perception {

nlohmann::json ToJson(const StageTimes& t) {
  return {{"points_ms", t.points_ms},           {"plane_ms", t.plane_ms}, {"hull_ms", t.hull_ms},
          {"prism_ms", t.prism_ms},             {"supervoxels_ms", t.supervoxels_ms},
          {"lccp_ms", t.lccp_ms},               {"objects_ms", t.objects_ms},
          {"total_ms", t.total_ms},             {"wall_ms", t.wall_ms}};
}

nlohmann::json ToJson(const SegmentationResult& r) {
  nlohmann::json outline = nlohmann::json::array();
  for (const auto& p : r.scene.table_hull_B) outline.push_back(declutter::ToJson(p));
  nlohmann::json objects = nlohmann::json::array();
  for (const TabletopObject& o : r.scene.objects) {
    objects.push_back({{"id", o.id.value()},
                       {"num_points", o.points_B.size()},
                       {"centroid_m", declutter::ToJson(o.centroid_B)},
                       {"box", {{"center_m", declutter::ToJson(o.box.center_B)},
                                {"axis0", declutter::ToJson(Eigen::Vector3d(o.box.axes_B.col(0)))},
                                {"extents_m", declutter::ToJson(o.box.extents_m)}}},
                       {"hull_vertices", o.hull.vertices.size()},
                       {"hull_triangles", o.hull.triangles.size()}});
  }
  nlohmann::json dropped = nlohmann::json::array();
  for (const DroppedSegment& d : r.dropped)
    dropped.push_back({{"segment_key", d.segment_key}, {"num_points", d.num_points}, {"centroid_m", declutter::ToJson(d.centroid_B)},
                       {"reason", d.reason}});
  return {{"status", ToString(r.status)},
          {"message", r.message},
          {"table", {{"normal", declutter::ToJson(r.scene.table.normal_B)}, {"offset_m", r.scene.table.offset_m}, {"outline_m", outline}}},
          {"num_input_points", r.input_pixels.size()},
          {"num_table_inliers", r.num_table_inliers},
          {"num_above_table", r.num_above_table},
          {"num_supervoxels", r.num_supervoxels},
          {"num_lccp_segments", r.num_lccp_segments},
          {"num_split_segments", r.num_split_segments},
          {"num_merged_fragments", r.num_merged_fragments},
          {"num_ledges", r.num_ledges},
          {"num_joined_top_pieces", r.num_joined_top_pieces},
          {"num_edge_points_removed", r.num_edge_points_removed},
          {"num_side_points_snapped", r.num_side_points_snapped},
          {"num_objects", r.scene.objects.size()},
          {"times", ToJson(r.times)},
          {"objects", objects},
          {"dropped_segments", dropped}};
}

std::array<std::uint8_t, 3> SegmentColor(int index) {
  static constexpr std::array<std::array<std::uint8_t, 3>, 12> kPalette{{{230, 25, 75},
                                                                         {60, 180, 75},
                                                                         {255, 225, 25},
                                                                         {0, 130, 200},
                                                                         {245, 130, 48},
                                                                         {145, 30, 180},
                                                                         {70, 240, 240},
                                                                         {240, 50, 230},
                                                                         {210, 245, 60},
                                                                         {250, 190, 212},
                                                                         {0, 128, 128},
                                                                         {170, 110, 40}}};
  return kPalette[static_cast<std::size_t>(std::abs(index)) % kPalette.size()];
}

namespace {
void Put(RgbImage* img, int u, int v, const std::array<std::uint8_t, 3>& c) {
  if (u < 0 || v < 0 || u >= img->width || v >= img->height) return;
  std::uint8_t* p = img->at(u, v);
  p[0] = c[0], p[1] = c[1], p[2] = c[2];
}
void Line(RgbImage* img, Eigen::Vector2d a, Eigen::Vector2d b, const std::array<std::uint8_t, 3>& c) {
  const int steps = std::min(100000, static_cast<int>(std::ceil((b - a).norm())) + 1);
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
    Put(img, static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), c);
  }
}
}  // namespace

RgbImage DrawCameraView(const DepthFrame& frame, const SegmentationResult& r) {
  const int w = frame.intrinsics.width, h = frame.intrinsics.height;
  RgbImage img(std::max(w, 1), std::max(h, 1), 0, 0, 0);
  if (frame.depth_m.size() != frame.size() || frame.size() == 0) return img;
  float zmin = std::numeric_limits<float>::infinity(), zmax = -zmin;
  for (int px : r.input_pixels) zmin = std::min(zmin, frame.depth_m[px]), zmax = std::max(zmax, frame.depth_m[px]);
  for (int px : r.input_pixels) {
    const float s = zmax > zmin ? (frame.depth_m[px] - zmin) / (zmax - zmin) : 0.5f;
    const auto g = static_cast<std::uint8_t>(40 + 120 * (1 - s));
    Put(&img, px % w, px / w, {g, g, g});
  }
  for (const DroppedSegment& d : r.dropped)
    for (int px : d.pixels) Put(&img, px % w, px / w, {255, 255, 255});
  for (std::size_t i = 0; i < r.object_pixels.size(); ++i)
    for (int px : r.object_pixels[i]) Put(&img, px % w, px / w, SegmentColor(static_cast<int>(i)));
  return img;
}

RgbImage DrawTopView(const SegmentationResult& r, double pixel_m) {
  const Eigen::Vector3d n = r.scene.table.normal_B;
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - n.x() * n;
  if (e1.norm() < 0.1) e1 = Eigen::Vector3d::UnitY() - n.y() * n;
  e1.normalize();
  const Eigen::Vector3d e2 = n.cross(e1);
  // Image: up = e1 (B's x, away from the robot), right = -e2, over the outline plus a margin.
  Eigen::Vector2d lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()), hi = -lo;
  const auto flat = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(e1.dot(p), e2.dot(p)); };
  for (const auto& p : r.scene.table_hull_B) lo = lo.cwiseMin(flat(p)), hi = hi.cwiseMax(flat(p));
  for (const auto& o : r.scene.objects)
    for (const auto& p : o.points_B) lo = lo.cwiseMin(flat(p)), hi = hi.cwiseMax(flat(p));
  if (!(hi.x() >= lo.x())) lo = Eigen::Vector2d(-0.5, -0.5), hi = Eigen::Vector2d(0.5, 0.5);
  lo -= Eigen::Vector2d::Constant(0.02);
  hi += Eigen::Vector2d::Constant(0.02);
  const int w = std::min(4000, static_cast<int>(std::ceil((hi.y() - lo.y()) / pixel_m)) + 1);
  const int h = std::min(4000, static_cast<int>(std::ceil((hi.x() - lo.x()) / pixel_m)) + 1);
  RgbImage img(w, h, 20, 20, 20);
  const auto to_px = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d q = flat(p);
    return Eigen::Vector2d((hi.y() - q.y()) / pixel_m, (hi.x() - q.x()) / pixel_m);
  };
  // Table outline filled grey (point-in-convex-polygon per pixel).
  const auto& outline = r.scene.table_hull_B;
  if (outline.size() >= 3) {
    std::vector<Eigen::Vector2d> poly;
    for (const auto& p : outline) poly.push_back(to_px(p));
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        int sign = 0;
        bool inside = true;
        for (std::size_t i = 0; i < poly.size() && inside; ++i) {
          const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
          const double c = (b - a).x() * (v - a.y()) - (b - a).y() * (u - a.x());
          const int s = c > 0 ? 1 : (c < 0 ? -1 : 0);
          if (s != 0 && sign != 0 && s != sign) inside = false;
          if (s != 0) sign = s;
        }
        if (inside) Put(&img, u, v, {90, 90, 90});
      }
    }
  }
  for (std::size_t i = 0; i < r.scene.objects.size(); ++i) {
    const TabletopObject& o = r.scene.objects[i];
    for (const auto& p : o.points_B) {
      const Eigen::Vector2d q = to_px(p);
      Put(&img, static_cast<int>(q.x()), static_cast<int>(q.y()), SegmentColor(static_cast<int>(i)));
    }
    const Eigen::Vector3d c = o.box.center_B - 0.5 * o.box.extents_m.z() * o.box.axes_B.col(2);
    const Eigen::Vector3d a0 = 0.5 * o.box.extents_m.x() * o.box.axes_B.col(0);
    const Eigen::Vector3d a1 = 0.5 * o.box.extents_m.y() * o.box.axes_B.col(1);
    const std::array<Eigen::Vector3d, 4> corners{{c + a0 + a1, c - a0 + a1, c - a0 - a1, c + a0 - a1}};
    for (int k = 0; k < 4; ++k) Line(&img, to_px(corners[k]), to_px(corners[(k + 1) % 4]), {255, 255, 255});
  }
  return img;
}

}  // namespace declutter::perception
