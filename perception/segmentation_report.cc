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

namespace {
constexpr Color kPanelMuted{110, 110, 110};
constexpr Color kPanelInk{25, 25, 25};
// Where object i is drawn in the camera image: the mean of its pixels, else its projected centroid.
Eigen::Vector2d ObjectPixel(const DepthFrame& frame, const SegmentationResult* seg,
                            const TabletopScene& scene, std::size_t i) {
  const int w = frame.intrinsics.width;
  if (seg && i < seg->object_pixels.size() && !seg->object_pixels[i].empty()) {
    Eigen::Vector2d sum(0, 0);
    for (int px : seg->object_pixels[i]) sum += Eigen::Vector2d(px % w, px / w);
    return sum / static_cast<double>(seg->object_pixels[i].size());
  }
  const Eigen::Vector3d p_C = frame.X_BC.inverse() * scene.objects[i].centroid_B;
  if (!(p_C.z() > 1e-3)) return {-1, -1};
  return {frame.intrinsics.fx * p_C.x() / p_C.z() + frame.intrinsics.cx,
          frame.intrinsics.fy * p_C.y() / p_C.z() + frame.intrinsics.cy};
}

}  // namespace

CameraPanelMap DrawCameraPanel(const DepthFrame& frame, const SegmentationResult* seg,
                               const TabletopScene& scene, Canvas* canvas, double x, double y, double w,
                               double h) {
  CameraPanelMap map;
  const int W = frame.intrinsics.width, H = frame.intrinsics.height;
  if (W <= 0 || H <= 0 || frame.rgb.size() != 3 * static_cast<std::size_t>(W) * H) {
    const Color grey{200, 200, 200};
    canvas->Rect(x, y, w, h, &grey, nullptr);
    canvas->Text(x + w / 2, y + h / 2 - 8, "no camera image", 13, kPanelMuted, TextAlign::kCenter);
    return map;
  }
  RgbImage img(W, H);
  img.data = frame.rgb;
  // Segments blended over the colour image in their id colour.
  if (seg) {
    for (std::size_t i = 0; i < seg->object_pixels.size() && i < scene.objects.size(); ++i) {
      const Color c = IdColor(scene.objects[i].id.value());
      for (int px : seg->object_pixels[i]) {
        std::uint8_t* q = &img.data[3 * static_cast<std::size_t>(px)];
        q[0] = static_cast<std::uint8_t>(0.4 * q[0] + 0.6 * c.r);
        q[1] = static_cast<std::uint8_t>(0.4 * q[1] + 0.6 * c.g);
        q[2] = static_cast<std::uint8_t>(0.4 * q[2] + 0.6 * c.b);
      }
    }
  }
  // Crop to the part of the table with the objects: every object pixel with a margin of a quarter of
  // their extent (at least 40 px); the whole table outline when there are no objects.
  double u0 = W, v0 = H, u1 = 0, v1 = 0;
  auto extend = [&](double u, double v) {
    u0 = std::min(u0, u), v0 = std::min(v0, v), u1 = std::max(u1, u), v1 = std::max(v1, v);
  };
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (seg && i < seg->object_pixels.size()) {
      for (int px : seg->object_pixels[i]) extend(px % W, px / W);
    } else {
      const Eigen::Vector2d p = ObjectPixel(frame, seg, scene, i);
      extend(p.x() - 30, p.y() - 30), extend(p.x() + 30, p.y() + 30);
    }
  }
  if (u1 > u0 && v1 > v0) {
    const double margin = std::max(40.0, 0.25 * std::max(u1 - u0, v1 - v0));
    u0 -= margin, v0 -= margin, u1 += margin, v1 += margin;
  } else {
    const Eigen::Isometry3d X_CB = frame.X_BC.inverse();
    for (const auto& p : scene.table_hull_B) {
      const Eigen::Vector3d p_C = X_CB * p;
      if (p_C.z() > 1e-3)
        extend(frame.intrinsics.fx * p_C.x() / p_C.z() + frame.intrinsics.cx,
               frame.intrinsics.fy * p_C.y() / p_C.z() + frame.intrinsics.cy);
    }
  }
  if (!(u1 > u0 && v1 > v0)) u0 = 0, v0 = 0, u1 = W, v1 = H;
  u0 = std::max(0.0, u0), v0 = std::max(0.0, v0), u1 = std::min<double>(W, u1), v1 = std::min<double>(H, v1);
  double cw = u1 - u0, ch = v1 - v0;
  const double aspect = w / h;
  if (cw / ch < aspect) {
    const double grow = ch * aspect - cw;
    cw = std::min<double>(W, ch * aspect);
    u0 = std::clamp(u0 - grow / 2, 0.0, W - cw);
  } else {
    const double grow = cw / aspect - ch;
    ch = std::min<double>(H, cw / aspect);
    v0 = std::clamp(v0 - grow / 2, 0.0, H - ch);
  }
  const int iu0 = static_cast<int>(std::floor(u0)), iv0 = static_cast<int>(std::floor(v0));
  const int icw = std::max(1, static_cast<int>(std::lround(cw))), ich = std::max(1, static_cast<int>(std::lround(ch)));
  // Fit the crop into the panel without distortion (it may still differ from the aspect at the border).
  const double s = std::min(w / icw, h / ich);
  const double dx = x + (w - icw * s) / 2, dy = y + (h - ich * s) / 2;
  const Color bg{60, 60, 60};
  canvas->Rect(x, y, w, h, &bg, nullptr);
  canvas->Image(img, iu0, iv0, icw, ich, dx, dy, icw * s, ich * s);
  map.u0 = iu0, map.v0 = iv0, map.x = dx, map.y = dy, map.scale = s;
  canvas->PushClip(x, y, w, h);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Eigen::Vector2d p = ObjectPixel(frame, seg, scene, i);
    if (p.x() < 0) continue;
    const Eigen::Vector2d q = map.ToCanvas(p);
    const double px = q.x(), py = q.y();
    canvas->Text(px, py - Canvas::LineHeight(12) / 2, "o" + std::to_string(scene.objects[i].id.value()), 12, kPanelInk,
                 TextAlign::kCenter, true, true);
  }
  canvas->PopClip();
  return map;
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
