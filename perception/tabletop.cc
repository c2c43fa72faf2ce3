#include "perception/tabletop.h"
#include "perception/tabletop_stages.h"

#include "perception/lccp.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>
#include <pcl/surface/convex_hull.h>
// Instantiated here from PCL's own implementation rather than taken from libpcl_surface, which
// pulls in VTK at start-up (issue 16); the hull itself is qhull's.
#include <pcl/surface/impl/convex_hull.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <unordered_map>

#include "common/error.h"
#include "common/json_reader.h"
#include "perception/polygon_2d.h"

namespace declutter::perception {

// ---------------------------------------------------------------------------------------------------
// Config
// ---------------------------------------------------------------------------------------------------

void SegmentationConfig::CheckRelations(const SegmentationConfig& c, const ConfigPath& where) {
  const auto fail = [&](const char* field, const std::string& what, double value) {
    where.Fail(field, what + " (got " + std::to_string(value) + ")");
  };
  if (!(c.max_range_m > c.min_range_m)) fail("max_range_m", "must exceed min_range_m", c.max_range_m);
  if (c.input_voxel_m > c.voxel_resolution_m)
    fail("input_voxel_m", "must not exceed voxel_resolution_m (sparser points break VCCS adjacency)", c.input_voxel_m);
  if (!(c.max_object_height_m > c.min_object_height_m))
    fail("max_object_height_m", "must exceed min_object_height_m", c.max_object_height_m);
  if (!(c.seed_resolution_m > c.voxel_resolution_m))
    fail("seed_resolution_m", "must exceed voxel_resolution_m", c.seed_resolution_m);
}

const char* ToString(PerceptionStatus status) {
  switch (status) {
    case PerceptionStatus::kOk: return "ok";
    case PerceptionStatus::kEmptyFrame: return "empty_frame";
    case PerceptionStatus::kInvalidFrame: return "invalid_frame";
    case PerceptionStatus::kNoValidDepth: return "no_valid_depth";
    case PerceptionStatus::kNoTable: return "no_table";
  }
  return "unknown";
}

TablePlane OrientedTablePlane(const Eigen::Vector4d& coefficients, const Eigen::Vector3d& viewpoint_B) {
  const Eigen::Vector3d n = coefficients.head<3>();
  const double norm = n.norm();
  DECLUTTER_THROW_UNLESS(norm > 1e-12 && std::isfinite(norm), coefficients.transpose());
  TablePlane plane;
  plane.normal_B = n / norm;
  plane.offset_m = coefficients[3] / norm;
  const double h = plane.Height(viewpoint_B);
  DECLUTTER_THROW_UNLESS(std::abs(h) > 1e-9, "viewpoint on the plane", viewpoint_B.transpose());
  if (h < 0) {
    plane.normal_B = -plane.normal_B;
    plane.offset_m = -plane.offset_m;
  }
  return plane;
}

// ---------------------------------------------------------------------------------------------------
// Pipeline
// ---------------------------------------------------------------------------------------------------
namespace {

/// CPU time of the calling thread [ms] (the pipeline is single-threaded): on a shared machine the
/// wall-clock time of a stage measures the other processes as much as the stage.
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}
double MsSince(double t0_ms) { return ThreadCpuMs() - t0_ms;
}

/// A segment's footprint on the table, for the side-fragment merge.
struct Footprint {
  std::uint32_t label;
  std::vector<Eigen::Vector2d> flat;  // projections of the points
  std::vector<float> h;               // heights of the points
  std::vector<Eigen::Vector2d> hull;
  double area;
  double top_m;
  int flat_points;
};

/// The footprints of the labelled segments (key 0 left out), by decreasing area (stable).
std::vector<Footprint> SegmentFootprints(const std::vector<Eigen::Vector3f>& points, const std::vector<float>& height,
                                         const std::vector<int>& above, const std::vector<char>& flat_point,
                                         const TablePlane& table,
                                         const std::map<std::uint32_t, std::vector<int>>& segments) {
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - table.normal_B.x() * table.normal_B;
  if (e1.norm() < 0.1) e1 = Eigen::Vector3d::UnitY() - table.normal_B.y() * table.normal_B;
  e1.normalize();
  const Eigen::Vector3f u = e1.cast<float>(), w = table.normal_B.cross(e1).cast<float>();
  std::vector<Footprint> prints;
  for (const auto& [label, members] : segments) {
    if (label == 0) continue;
    Footprint f{label, {}, {}, {}, 0.0, -std::numeric_limits<double>::infinity(), 0};
    f.flat.reserve(members.size());
    f.h.reserve(members.size());
    for (int j : members) {
      const Eigen::Vector3f& p = points[above[j]];
      f.flat.emplace_back(u.dot(p), w.dot(p));
      f.h.push_back(height[above[j]]);
      f.top_m = std::max(f.top_m, static_cast<double>(height[above[j]]));
      f.flat_points += flat_point.empty() ? 0 : flat_point[j];
    }
    f.hull = ConvexHull2d(f.flat);
    f.area = f.hull.size() >= 3 ? PolygonArea(f.hull) : 0.0;
    prints.push_back(std::move(f));
  }
  std::stable_sort(prints.begin(), prints.end(), [](const Footprint& a, const Footprint& b) { return a.area > b.area; });
  return prints;
}

/// A segment with a top of its own is an object, not a side fragment.
bool HasTop(const Footprint& f, const SegmentationConfig& config) {
  return f.flat_points >= config.top_min_points && 2 * f.flat_points >= static_cast<int>(f.flat.size());
}

/// Visits fragment f against `roots`: merges it into the root whose band holds most of it, or splits
/// it among several roots it flanks; returns false if it stays (a root itself). With `split_only`,
/// only a fragment that reaches above the lowest root it flanks by top_min_points points is split.
bool VisitFragment(const Footprint& f, const std::vector<const Footprint*>& roots, bool split_only,
                   const SegmentationConfig& config, std::map<std::uint32_t, std::vector<int>>* segments) {
  const Footprint* parent = nullptr;
  double best_share = 0;
  std::vector<const Footprint*> flanked;      // roots it may flank
  std::vector<std::vector<double>> distance;  // per flanked root, per point: distance to its outline
  std::vector<char> in_any(f.flat.size(), 0);
  // A point may flank a root no lower than itself (less fragment_max_rise_m): a side face that
  // LCCP joined across two objects of different heights reaches above the lower one only where it
  // is the taller one's.
  for (const Footprint* root : HasTop(f, config) ? std::vector<const Footprint*>{} : roots) {
    if (root == &f || root->hull.size() < 3) continue;
    std::vector<double> d(f.flat.size());
    std::size_t in_band = 0;
    for (std::size_t i = 0; i < f.flat.size(); ++i) {
      const bool reachable = f.h[i] <= root->top_m + config.fragment_max_rise_m;
      d[i] = reachable ? DistanceToBoundary(root->hull, f.flat[i]) : std::numeric_limits<double>::infinity();
      const bool in = d[i] <= config.fragment_band_m;
      in_band += in;
      in_any[i] |= in;
    }
    const double share = static_cast<double>(in_band) / f.flat.size();
    if (f.top_m <= root->top_m + config.fragment_max_rise_m && share >= config.fragment_min_share && share > best_share)
      best_share = share, parent = root;
    if (in_band > 0) flanked.push_back(root), distance.push_back(std::move(d));
  }
  std::vector<int>& from = (*segments)[f.label];
  if (parent != nullptr && !split_only) {
    std::vector<int>& into = (*segments)[parent->label];
    into.insert(into.end(), from.begin(), from.end());
    std::sort(into.begin(), into.end());
    segments->erase(f.label);
    return true;
  }
  // A fragment along the sides of several objects (their coplanar side faces, which LCCP joins)
  // is split among them, each point to the nearest outline it may flank.
  const double share_any = static_cast<double>(std::count(in_any.begin(), in_any.end(), 1)) / std::max<std::size_t>(1, f.flat.size());
  if (flanked.size() < 2 || share_any < config.fragment_min_share) return false;
  std::size_t tallest = 0, lowest = 0;
  for (std::size_t r = 1; r < flanked.size(); ++r) {
    if (flanked[r]->top_m > flanked[tallest]->top_m) tallest = r;
    if (flanked[r]->top_m < flanked[lowest]->top_m) lowest = r;
  }
  if (split_only) {
    int higher = 0;
    for (float h : f.h) higher += h > flanked[lowest]->top_m + config.fragment_max_rise_m;
    if (higher < config.top_min_points) return false;
  }
  for (std::size_t i = 0; i < f.flat.size(); ++i) {
    std::size_t best = tallest;  // a point above every root's reach goes to the tallest
    for (std::size_t r = 0; r < flanked.size(); ++r)
      if (distance[r][i] < distance[best][i]) best = r;
    (*segments)[flanked[best]->label].push_back(from[i]);
  }
  for (const Footprint* root : flanked) {
    std::vector<int>& into = (*segments)[root->label];
    std::sort(into.begin(), into.end());
  }
  segments->erase(f.label);
  return true;
}

}  // namespace

int MergeSideFragments(const std::vector<Eigen::Vector3f>& points, const std::vector<float>& height,
                       const std::vector<int>& above, const std::vector<char>& flat_point, const TablePlane& table,
                       const SegmentationConfig& config, std::map<std::uint32_t, std::vector<int>>* segments) {
  const std::vector<Footprint> prints = SegmentFootprints(points, height, above, flat_point, table, *segments);
  std::vector<const Footprint*> roots;
  int merged = 0;
  for (const Footprint& f : prints) {
    if (VisitFragment(f, roots, false, config, segments)) ++merged;
    else roots.push_back(&f);
  }
  // A fragment with no top that came before the tops it flanks (a side face seen at grazing
  // incidence scatters over a footprint wider than its top) is split among the objects with tops
  // that it flanks if it reaches above the lowest of them by at least top_min_points points: the
  // side faces of a short and a tall object in one plane, which LCCP joined. One that stays below
  // them all is left alone: it may as well be the side of a box under another of its width.
  std::vector<const Footprint*> topped;
  for (const Footprint* r : roots)
    if (HasTop(*r, config)) topped.push_back(r);
  for (const Footprint* r : roots)
    if (!HasTop(*r, config) && VisitFragment(*r, topped, true, config, segments)) ++merged;
  return merged;
}

namespace {

/// In-plane coordinates of points on the table (e1 from B's x axis where possible).
struct PlaneBasis {
  Eigen::Vector3f u, w;
  explicit PlaneBasis(const TablePlane& table) {
    Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - table.normal_B.x() * table.normal_B;
    if (e1.norm() < 0.1) e1 = Eigen::Vector3d::UnitY() - table.normal_B.y() * table.normal_B;
    e1.normalize();
    u = e1.cast<float>();
    w = table.normal_B.cross(e1).cast<float>();
  }
  Eigen::Vector2d Flat(const Eigen::Vector3f& p) const { return {u.dot(p), w.dot(p)}; }
};

/// A flat top: adjacent upward-facing supervoxels at similar heights.
struct TopSurface {
  std::vector<int> members;          // indices into `above`
  std::vector<Eigen::Vector2d> hull; // footprint, counter-clockwise
  double height_m = 0;               // 95th percentile of the members' heights
  Eigen::Vector3d centroid_B = Eigen::Vector3d::Zero();  // mean of the members
};

/// Fills a surface's centroid, hull and height from its members; false (the surface is dropped)
/// when it has fewer than top_min_points members or its footprint is degenerate.
bool FinishTopSurface(const std::vector<int>& above, const std::vector<Eigen::Vector3f>& points,
                      const std::vector<float>& height, const PlaneBasis& basis, const SegmentationConfig& config,
                      TopSurface* top) {
  if (static_cast<int>(top->members.size()) < config.top_min_points) return false;
  std::vector<Eigen::Vector2d> flat;
  std::vector<double> h;
  for (int j : top->members) {
    flat.push_back(basis.Flat(points[above[j]]));
    h.push_back(height[above[j]]);
    top->centroid_B += points[above[j]].cast<double>();
  }
  top->centroid_B /= static_cast<double>(top->members.size());
  top->hull = ConvexHull2d(flat);
  if (top->hull.size() < 3) return false;
  const std::size_t k = std::min(h.size() - 1, static_cast<std::size_t>(0.95 * h.size()));
  std::nth_element(h.begin(), h.begin() + k, h.end());
  top->height_m = h[k];
  return true;
}

/// True if the depth image shows a gap between the surface points a_B and b_B (see
/// SegmentationConfig::top_gap_m): walking the image line between their pixels, at least
/// top_gap_min_pixels pixels (on the line or on one of two parallel lines 2 px to either side) either measure a point lower than both a and b by more than top_gap_m (the
/// camera sees past them: the table or a side face down in a gap between two objects) or have no
/// measurement (the projector's shadow down in such a gap). If the line also crosses something higher
/// than both by more than top_gap_m (an object standing on the surface), pixels without a measurement
/// are its shadow and do not count.
bool GapBetween(const DepthFrame& frame, const Eigen::Isometry3d& X_CB, const TablePlane& table, const Eigen::Vector3d& a_B,
                const Eigen::Vector3d& b_B, const SegmentationConfig& config, int* higher_pixels = nullptr) {
  if (higher_pixels) *higher_pixels = 0;
  const CameraIntrinsics& k = frame.intrinsics;
  const Eigen::Vector3d a = X_CB * a_B, b = X_CB * b_B;
  if (!(a.z() > 0) || !(b.z() > 0)) return false;
  const double ua = k.fx * a.x() / a.z() + k.cx, va = k.fy * a.y() / a.z() + k.cy;
  const double ub = k.fx * b.x() / b.z() + k.cx, vb = k.fy * b.y() / b.z() + k.cy;
  const int steps = static_cast<int>(std::ceil(std::max(std::abs(ub - ua), std::abs(vb - va))));
  if (steps < 2 || steps > 4 * (k.width + k.height)) return false;
  const double ha = table.Height(a_B), hb = table.Height(b_B);
  const double floor_m = std::min(ha, hb) - config.top_gap_m, ceiling_m = std::max(ha, hb) + config.top_gap_m;
  // Three parallel lines, 2 px apart: the sensor's lateral noise fills a narrow gap in places.
  const double len = std::hypot(ub - ua, vb - va);
  const double nu = -(vb - va) / len, nv = (ub - ua) / len;
  for (const double offset : {0.0, -2.0, 2.0}) {
    int deep = 0, unmeasured = 0, higher = 0;
    for (int s = 1; s < steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      const int u = static_cast<int>(std::lround(ua + t * (ub - ua) + offset * nu));
      const int v = static_cast<int>(std::lround(va + t * (vb - va) + offset * nv));
      if (u < 0 || u >= k.width || v < 0 || v >= k.height) continue;
      const float z = frame.depth_m[static_cast<std::size_t>(v) * k.width + u];
      if (!std::isfinite(z) || z < config.min_range_m || z > config.max_range_m) {
        ++unmeasured;
        continue;
      }
      const double h = table.Height(frame.X_BC * frame.PointC(u, v, z));
      deep += h < floor_m;
      higher += h > ceiling_m;
    }
    if (higher_pixels && offset == 0.0) *higher_pixels = higher;
    if (deep + (higher > 0 ? 0 : unmeasured) >= config.top_gap_min_pixels) return true;
  }
  return false;
}

/// Finds the tops among the supervoxels (see SegmentationConfig::split_multi_top).
std::vector<TopSurface> FindTops(const std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr>& supervoxels,
                                 const std::multimap<std::uint32_t, std::uint32_t>& adjacency,
                                 const std::vector<std::uint32_t>& sv_of_point, const std::vector<Eigen::Vector3f>& points,
                                 const std::vector<float>& height, const std::vector<int>& above, const TablePlane& table,
                                 const DepthFrame& frame, const SegmentationConfig& config) {
  const Eigen::Isometry3d X_CB = frame.X_BC.inverse();
  const Eigen::Vector3f n = table.normal_B.cast<float>();
  const float cos_tilt = static_cast<float>(std::cos(config.top_max_tilt_rad));
  std::map<std::uint32_t, std::uint32_t> parent;  // union-find over flat supervoxels
  std::map<std::uint32_t, float> sv_height;
  for (const auto& [label, sv] : supervoxels) {
    const Eigen::Vector3f normal(sv->normal_.normal_x, sv->normal_.normal_y, sv->normal_.normal_z);
    if (!normal.allFinite() || std::abs(normal.dot(n)) < cos_tilt * normal.norm()) continue;
    parent[label] = label;
    sv_height[label] = n.dot(Eigen::Vector3f(sv->centroid_.x, sv->centroid_.y, sv->centroid_.z)) + static_cast<float>(table.offset_m);
  }
  const auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  // Edges between flat supervoxels of similar height, and those across which the image shows a gap.
  // The sensor's lateral noise fills a narrow gap in places, so a few lines across it see none: an
  // edge between two supervoxels that both border a gap elsewhere does not join them either.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::vector<char> gap;
  std::map<std::uint32_t, char> borders_gap;
  for (const auto& [a, b] : adjacency) {
    if (a >= b || !parent.count(a) || !parent.count(b)) continue;  // each undirected edge once
    if (std::abs(sv_height[a] - sv_height[b]) > config.top_step_m) continue;
    bool g = false;
    if (config.top_gap_m > 0) {
      const auto& ca = supervoxels.at(a)->centroid_, &cb = supervoxels.at(b)->centroid_;
      g = GapBetween(frame, X_CB, table, Eigen::Vector3d(ca.x, ca.y, ca.z), Eigen::Vector3d(cb.x, cb.y, cb.z), config);
    }
    if (g) borders_gap[a] = borders_gap[b] = 1;
    edges.emplace_back(a, b);
    gap.push_back(g);
  }
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto [a, b] = edges[e];
    if (gap[e] || (borders_gap.count(a) && borders_gap.count(b))) continue;
    const std::uint32_t ra = find(a), rb = find(b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::map<std::uint32_t, TopSurface> by_root;
  for (std::size_t j = 0; j < sv_of_point.size(); ++j)
    if (parent.count(sv_of_point[j])) by_root[find(sv_of_point[j])].members.push_back(static_cast<int>(j));
  const PlaneBasis basis(table);
  std::vector<TopSurface> tops;
  for (auto& [root, top] : by_root)
    if (FinishTopSurface(above, points, height, basis, config, &top)) tops.push_back(std::move(top));
  return tops;
}

/// Ledges: narrow flat strips that no flat supervoxel covers (the visible rim of a box under a box of
/// nearly its size, where every supervoxel straddles the rim and the upper box's side). A point is
/// flat if its 4 image neighbours have points within ledge_tolerance_m of its height; 4-connected flat
/// points within that tolerance of each other form a ledge, kept if it has top_min_points points.
std::vector<TopSurface> FindLedges(const CameraIntrinsics& k, const std::vector<int>& input_pixels,
                                   const std::vector<int>& above, const std::vector<Eigen::Vector3f>& points,
                                   const std::vector<float>& height, const std::vector<TopSurface>& tops,
                                   const TablePlane& table, const SegmentationConfig& config) {
  std::vector<int> index(static_cast<std::size_t>(k.width) * k.height, -1);  // pixel -> index into `above`
  for (std::size_t j = 0; j < above.size(); ++j) index[input_pixels[above[j]]] = static_cast<int>(j);
  std::vector<char> in_top(above.size(), 0);
  for (const TopSurface& t : tops)
    for (int j : t.members) in_top[j] = 1;
  const float tol = static_cast<float>(config.ledge_tolerance_m);
  const auto neighbour = [&](int px, int du, int dv) {
    const int u = px % k.width + du, v = px / k.width + dv;
    if (u < 0 || u >= k.width || v < 0 || v >= k.height) return -1;
    return index[static_cast<std::size_t>(v) * k.width + u];
  };
  constexpr int kDu[4] = {1, -1, 0, 0}, kDv[4] = {0, 0, 1, -1};
  std::vector<char> flat(above.size(), 0);
  for (std::size_t j = 0; j < above.size(); ++j) {
    if (in_top[j]) continue;
    const int px = input_pixels[above[j]];
    const float h = height[above[j]];
    bool ok = true;
    for (int d = 0; d < 4 && ok; ++d) {
      const int q = neighbour(px, kDu[d], kDv[d]);
      ok = q >= 0 && std::abs(height[above[q]] - h) <= tol;
    }
    flat[j] = ok;
  }
  std::vector<int> parent(above.size());
  for (std::size_t j = 0; j < above.size(); ++j) parent[j] = static_cast<int>(j);
  const auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t j = 0; j < above.size(); ++j) {
    if (!flat[j]) continue;
    const int px = input_pixels[above[j]];
    for (int d = 0; d < 4; d += 2) {  // right and down
      const int q = neighbour(px, kDu[d], kDv[d]);
      if (q < 0 || !flat[q] || std::abs(height[above[q]] - height[above[j]]) > tol) continue;
      const int a = find(static_cast<int>(j)), b = find(q);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::map<int, TopSurface> by_root;
  for (std::size_t j = 0; j < above.size(); ++j)
    if (flat[j]) by_root[find(static_cast<int>(j))].members.push_back(static_cast<int>(j));
  const PlaneBasis basis(table);
  std::vector<TopSurface> ledges;
  for (auto& [root, top] : by_root)
    if (FinishTopSurface(above, points, height, basis, config, &top)) ledges.push_back(std::move(top));
  return ledges;
}

/// The tops of each segment joined into surfaces (SplitMultiTopSegments' first stage).
struct JoinedTops {
  std::vector<TopSurface> joined;                              // all segments' joined tops
  std::vector<int> segment;                                    // per joined top: its segment
  std::vector<std::vector<Eigen::Vector3d>> centroids;         // per joined top: the centroids of the tops in it
  std::vector<std::vector<int>> of_segment;                    // per segment: its joined tops
};

/// Tops per segment (indices into `tops`): a top belongs to the segment holding most of its points.
/// `segment_of` maps each point of `above` to its segment (-1: none).
std::vector<std::vector<int>> TopsPerSegment(const std::vector<TopSurface>& tops, const std::vector<int>& segment_of,
                                             std::size_t num_segments) {
  std::vector<std::vector<int>> tops_of(num_segments);
  for (std::size_t t = 0; t < tops.size(); ++t) {
    std::map<int, int> count;
    for (int j : tops[t].members)
      if (segment_of[j] >= 0) ++count[segment_of[j]];
    for (const auto& [seg, c] : count)
      if (2 * c > static_cast<int>(tops[t].members.size())) tops_of[seg].push_back(static_cast<int>(t));
  }
  return tops_of;
}

/// Tops of one segment at the same height are parts of one surface (a top partly hidden by an object
/// on it): joined, from the lowest up, unless the image shows a gap between them (two objects of one
/// height side by side, which LCCP joined).
JoinedTops JoinSegmentTops(const std::vector<TopSurface>& tops, const std::vector<std::vector<int>>& tops_of,
                           const TablePlane& table, const DepthFrame& frame, const SegmentationConfig& config) {
  JoinedTops out;
  out.of_segment.resize(tops_of.size());
  const Eigen::Isometry3d X_CB = frame.X_BC.inverse();
  for (std::size_t seg = 0; seg < tops_of.size(); ++seg) {
    std::vector<int> order = tops_of[seg];
    std::sort(order.begin(), order.end(), [&](int a, int b) { return tops[a].height_m < tops[b].height_m; });
    for (int t : order) {
      int into = -1;
      for (int q : out.of_segment[seg]) {
        if (tops[t].height_m - out.joined[q].height_m > config.top_step_m) continue;
        bool gap = config.top_gap_m > 0;
        for (const Eigen::Vector3d& c : out.centroids[q])
          if (!gap || !GapBetween(frame, X_CB, table, c, tops[t].centroid_B, config)) gap = false;
        if (!gap) {
          into = q;
          break;
        }
      }
      if (into >= 0) {
        TopSurface& j = out.joined[into];
        std::vector<Eigen::Vector2d> corners = j.hull;
        corners.insert(corners.end(), tops[t].hull.begin(), tops[t].hull.end());
        j.hull = ConvexHull2d(corners);
        j.height_m = std::max(j.height_m, tops[t].height_m);
        out.centroids[into].push_back(tops[t].centroid_B);
        continue;
      }
      out.of_segment[seg].push_back(static_cast<int>(out.joined.size()));
      out.joined.push_back(tops[t]);
      out.segment.push_back(static_cast<int>(seg));
      out.centroids.push_back({tops[t].centroid_B});
    }
  }
  return out;
}

/// The lowest of the `joined` tops among `candidates` whose widened footprint covers q and that is
/// not lower than h; among such tops of about the same height (within top_step_m: objects of one
/// height side by side), the nearest. -1 if none; `*nearest` is set to the nearest candidate.
int LowestCover(const std::vector<TopSurface>& joined, const std::vector<int>& candidates, const Eigen::Vector2d& q,
                double h, const SegmentationConfig& config, int* nearest) {
  double best_height = std::numeric_limits<double>::infinity(), best_distance = best_height;
  std::vector<std::pair<int, double>> eligible;
  for (int k : candidates) {
    const TopSurface& top = joined[k];
    const double distance = InsideConvexPolygon(top.hull, q) ? 0.0 : DistanceToBoundary(top.hull, q);
    if (distance < best_distance) best_distance = distance, *nearest = k;
    if (distance <= config.fragment_band_m && top.height_m >= h - config.top_height_tolerance_m) {
      eligible.emplace_back(k, distance);
      best_height = std::min(best_height, top.height_m);
    }
  }
  int best = -1;
  double closest = std::numeric_limits<double>::infinity();
  for (const auto& [k, distance] : eligible) {
    if (joined[k].height_m > best_height + config.top_step_m || !(distance < closest)) continue;
    closest = distance;
    best = k;
  }
  return best;
}

/// Splits segments among their tops and hands points a segment's tops cannot explain (higher than all
/// of them) to the lowest other top that covers them; returns the number of segments changed.
int SplitMultiTopSegments(const std::vector<TopSurface>& tops, const std::vector<Eigen::Vector3f>& points,
                          const std::vector<float>& height, const std::vector<int>& above, const TablePlane& table,
                          const DepthFrame& frame, const SegmentationConfig& config, std::map<std::uint32_t, std::vector<int>>* segments) {
  std::vector<int> segment_of(above.size(), -1);  // index into `keys`
  std::vector<std::uint32_t> keys;
  for (const auto& [key, members] : *segments) {
    if (key == 0) continue;
    for (int j : members) segment_of[j] = static_cast<int>(keys.size());
    keys.push_back(key);
  }
  const JoinedTops jt = JoinSegmentTops(tops, TopsPerSegment(tops, segment_of, keys.size()), table, frame, config);
  const std::vector<TopSurface>& joined = jt.joined;
  const PlaneBasis basis(table);
  std::vector<int> all(joined.size());
  for (std::size_t k = 0; k < joined.size(); ++k) all[k] = static_cast<int>(k);
  std::vector<std::vector<int>> parts(joined.size());
  std::vector<char> changed(keys.size(), 0);
  for (std::size_t seg = 0; seg < keys.size(); ++seg) {
    if (jt.of_segment[seg].empty()) continue;
    if (jt.of_segment[seg].size() > 1) changed[seg] = 1;
    for (int j : (*segments)[keys[seg]]) {
      const Eigen::Vector2d q = basis.Flat(points[above[j]]);
      const double h = height[above[j]];
      int nearest = jt.of_segment[seg].front();
      int k = LowestCover(joined, jt.of_segment[seg], q, h, config, &nearest);
      if (k < 0) {
        int unused = -1;
        const int other = LowestCover(joined, all, q, h, config, &unused);
        if (other >= 0 && jt.segment[other] != static_cast<int>(seg)) {
          k = other;
          changed[seg] = changed[jt.segment[other]] = 1;
        }
      }
      parts[k >= 0 ? k : nearest].push_back(j);
    }
  }
  const int count = static_cast<int>(std::count(changed.begin(), changed.end(), 1));
  for (std::size_t seg = 0; seg < keys.size(); ++seg)
    if (!jt.of_segment[seg].empty()) segments->erase(keys[seg]);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    std::vector<int>& part = parts[k];
    if (part.empty()) continue;
    std::sort(part.begin(), part.end());
    const std::uint32_t key = static_cast<std::uint32_t>(part.front()) + 1;
    (*segments)[key] = std::move(part);
  }
  return count;
}

/// Per pixel of the frame: 1 if it votes in the image filters below (it has a point, or it has no
/// measurement at all: a shadow, a hole), 0 if it has a valid depth but no point (thinned out by
/// input_voxel_m), which abstains.
std::vector<char> VotingPixels(const DepthFrame& frame, const SegmentationConfig& config, const std::vector<int>& input_pixels) {
  std::vector<char> votes(frame.size(), 0);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const float z = frame.depth_m[i];
    votes[i] = !(std::isfinite(z) && z >= config.min_range_m && z <= config.max_range_m);
  }
  for (int px : input_pixels) votes[px] = 1;
  return votes;
}

/// Majority filter of the segments' masks in the image (see SegmentationConfig::clean_edges): drops
/// every segment point of which fewer than edge_min_same_share of the voting 8-neighbours
/// (VotingPixels) lie in its segment; pixels without a measurement count as not in it, so that a
/// pixel that took an object's depth from across a shadow's edge is dropped too. Label 0 (VCCS'
/// unlabelled points) is left alone. Returns the number of points dropped.
int CleanSegmentEdges(const CameraIntrinsics& k, const std::vector<int>& input_pixels, const std::vector<int>& above,
                      const std::vector<char>& votes, const SegmentationConfig& config,
                      std::map<std::uint32_t, std::vector<int>>* segments) {
  constexpr int kNone = -1;
  std::vector<int> owner(static_cast<std::size_t>(k.width) * k.height, kNone);
  std::vector<std::vector<int>*> lists;
  for (auto& [key, members] : *segments) {
    if (key == 0) continue;
    for (int j : members) owner[input_pixels[above[j]]] = static_cast<int>(lists.size());
    lists.push_back(&members);
  }
  int removed = 0;
  for (std::size_t s = 0; s < lists.size(); ++s) {
    std::vector<int>& members = *lists[s];
    std::size_t kept = 0;
    for (int j : members) {
      const int px = input_pixels[above[j]];
      const int u = px % k.width, v = px / k.width;
      int voting = 0, same = 0;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          if ((du == 0 && dv == 0) || u + du < 0 || u + du >= k.width || v + dv < 0 || v + dv >= k.height) continue;
          const int q = px + dv * k.width + du;
          voting += votes[q];
          same += owner[q] == static_cast<int>(s);
        }
      }
      if (voting > 0 && same < config.edge_min_same_share * voting) {
        ++removed;
        continue;
      }
      members[kept++] = j;
    }
    members.resize(kept);
  }
  // Filtered against the unfiltered masks (the decisions above all saw the same image); segments
  // left empty are removed.
  for (auto it = segments->begin(); it != segments->end();) it = it->second.empty() ? segments->erase(it) : std::next(it);
  return removed;
}

/// Moves an object's side points onto the outline of its top (see SegmentationConfig::snap_side_points);
/// returns the number of points moved. `pixels` are the points' pixels, `votes` the VotingPixels,
/// `scratch` a zeroed image (left zeroed).
int SnapSidePoints(const CameraIntrinsics& k, const std::vector<int>& pixels, const std::vector<char>& votes,
                   const TablePlane& table, const SegmentationConfig& config, std::vector<char>* scratch,
                   std::vector<Eigen::Vector3d>* points_B) {
  const std::size_t n = points_B->size();
  if (n < 3) return 0;
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i) h[i] = table.Height((*points_B)[i]);
  std::vector<double> sorted = h;
  const std::size_t top_index = std::min(n - 1, static_cast<std::size_t>(0.98 * n));  // as the box's top
  std::nth_element(sorted.begin(), sorted.begin() + top_index, sorted.end());
  const double top_m = sorted[top_index];
  // The top: points within top_band_m of it, filtered as the segments' masks (CleanSegmentEdges): a
  // side pixel that measured the top's depth (a lateral shift up the side face) comes back at the
  // top's height outside the top's outline, surrounded by side pixels.
  std::vector<char>& in_top = *scratch;
  for (std::size_t i = 0; i < n; ++i) in_top[pixels[i]] = h[i] >= top_m - config.top_band_m;
  std::vector<char> top_point(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!in_top[pixels[i]]) continue;
    const int px = pixels[i], u = px % k.width, v = px / k.width;
    int valid = 0, same = 0;
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        if ((du == 0 && dv == 0) || u + du < 0 || u + du >= k.width || v + dv < 0 || v + dv >= k.height) continue;
        const int q = px + dv * k.width + du;
        valid += votes[q];
        same += in_top[q];
      }
    }
    top_point[i] = !(valid > 0 && same < config.top_min_same_share * valid);
  }
  for (int px : pixels) in_top[px] = 0;
  const PlaneBasis basis(table);
  std::vector<Eigen::Vector2d> all, top;
  all.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    all.push_back(basis.Flat((*points_B)[i].cast<float>()));
    if (top_point[i]) top.push_back(all.back());
  }
  const std::vector<Eigen::Vector2d> top_hull = ConvexHull2d(top), all_hull = ConvexHull2d(all);
  if (top_hull.size() < 3 || all_hull.size() < 3) return 0;
  if (PolygonArea(top_hull) < config.footprint_min_top_share * PolygonArea(all_hull)) return 0;
  const Eigen::Vector3d e1 = basis.u.cast<double>(), e2 = basis.w.cast<double>();
  int moved = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (top_point[i] || InsideConvexPolygon(top_hull, all[i])) continue;
    const Eigen::Vector2d q = ClosestBoundaryPoint(top_hull, all[i]) - all[i];
    (*points_B)[i] += q.x() * e1 + q.y() * e2;
    ++moved;
  }
  return moved;
}

/// Joins segments that are pieces of one top split by an object standing on it (see
/// SegmentationConfig::merge_occluded_tops); returns the number of segments joined into another.
int MergeOccludedTops(const std::vector<Eigen::Vector3f>& points, const std::vector<float>& height,
                      const std::vector<int>& above, const std::vector<char>& flat_point, const TablePlane& table,
                      const DepthFrame& frame, const SegmentationConfig& config,
                      std::map<std::uint32_t, std::vector<int>>* segments) {
  struct Piece {
    std::uint32_t key;
    double top_m;
    Eigen::Vector3d top_centroid_B;
  };
  std::vector<Piece> pieces;
  for (const auto& [key, members] : *segments) {
    if (key == 0 || static_cast<int>(members.size()) < config.top_min_points) continue;
    int flat = 0;
    std::vector<float> h;
    h.reserve(members.size());
    for (int j : members) {
      flat += flat_point.empty() ? 0 : flat_point[j];
      h.push_back(height[above[j]]);
    }
    if (flat < config.top_min_points || 2 * flat < static_cast<int>(members.size())) continue;  // no top of its own
    const std::size_t k = std::min(h.size() - 1, static_cast<std::size_t>(0.95 * h.size()));
    std::nth_element(h.begin(), h.begin() + k, h.end());
    Piece p{key, h[k], Eigen::Vector3d::Zero()};
    int n = 0;
    for (int j : members) {
      if (height[above[j]] < p.top_m - config.top_step_m) continue;
      p.top_centroid_B += points[above[j]].cast<double>();
      ++n;
    }
    p.top_centroid_B /= std::max(1, n);
    pieces.push_back(p);
  }
  // Union-find over pieces.
  std::vector<int> parent(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) parent[i] = static_cast<int>(i);
  const auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const Eigen::Isometry3d X_CB = frame.X_BC.inverse();
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    for (std::size_t j = i + 1; j < pieces.size(); ++j) {
      if (std::abs(pieces[i].top_m - pieces[j].top_m) > config.occluded_top_max_step_m) continue;
      const Eigen::Vector3d d = pieces[i].top_centroid_B - pieces[j].top_centroid_B;
      if ((d - d.dot(table.normal_B) * table.normal_B).norm() > config.occluded_top_max_distance_m) continue;
      int higher = 0;
      if (GapBetween(frame, X_CB, table, pieces[i].top_centroid_B, pieces[j].top_centroid_B, config, &higher)) continue;
      if (higher < config.top_gap_min_pixels) continue;  // nothing stands between them: two objects
      const int a = find(static_cast<int>(i)), b = find(static_cast<int>(j));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  int joined = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const int root = find(static_cast<int>(i));
    if (root == static_cast<int>(i)) continue;
    std::vector<int>& into = (*segments)[pieces[root].key];
    std::vector<int>& from = (*segments)[pieces[i].key];
    into.insert(into.end(), from.begin(), from.end());
    segments->erase(pieces[i].key);
    ++joined;
  }
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (find(static_cast<int>(i)) == static_cast<int>(i)) {
      std::vector<int>& m = (*segments)[pieces[i].key];
      std::sort(m.begin(), m.end());
    }
  return joined;
}

/// Fails the result with `status` and `message`.
SegmentationResult Fail(SegmentationResult r, PerceptionStatus status, std::string message) {
  r.status = status;
  r.message = std::move(message);
  r.scene.objects.clear();
  r.object_pixels.clear();
  return r;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// The stages (perception/tabletop_stages.h)
// ---------------------------------------------------------------------------------------------------

void FrameToPoints(const DepthFrame& frame, const SegmentationConfig& config, std::vector<Eigen::Vector3f>* points_B,
                   std::vector<int>* pixels) {
  const CameraIntrinsics& k = frame.intrinsics;
  const Eigen::Matrix3f R = frame.X_BC.linear().cast<float>();
  const Eigen::Vector3f t = frame.X_BC.translation().cast<float>();
  const float inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  points_B->clear();
  pixels->clear();
  points_B->reserve(frame.size());
  pixels->reserve(frame.size());
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const int index = v * k.width + u;
      const float z = frame.depth_m[index];
      if (!std::isfinite(z) || z < config.min_range_m || z > config.max_range_m) continue;
      const Eigen::Vector3f p_C((u - static_cast<float>(k.cx)) * z * inv_fx, (v - static_cast<float>(k.cy)) * z * inv_fy, z);
      points_B->push_back(R * p_C + t);
      pixels->push_back(index);
    }
  }
  if (config.input_voxel_m <= 0) return;
  const double inv_leaf = 1.0 / config.input_voxel_m;
  std::unordered_map<std::uint64_t, int> first_in_voxel;
  first_in_voxel.reserve(points_B->size() / 4 + 1);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points_B->size(); ++i) {
    const Eigen::Vector3f& p = (*points_B)[i];
    const auto cell = [&](float x) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x * inv_leaf)) & 0x1FFFFF); };
    const std::uint64_t key = cell(p.x()) | (cell(p.y()) << 21) | (cell(p.z()) << 42);
    if (!first_in_voxel.emplace(key, static_cast<int>(i)).second) continue;
    (*points_B)[kept] = p;
    (*pixels)[kept] = (*pixels)[i];
    ++kept;
  }
  points_B->resize(kept);
  pixels->resize(kept);
}

std::optional<TablePlane> FitTablePlane(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& p_BC,
                                        const SegmentationConfig& config, std::string* why) {
  const std::size_t stride = (points.size() + config.table_ransac_max_points - 1) / config.table_ransac_max_points;
  pcl::PointCloud<pcl::PointXYZ>::Ptr sample(new pcl::PointCloud<pcl::PointXYZ>);
  sample->reserve(points.size() / stride + 1);
  for (std::size_t i = 0; i < points.size(); i += stride) sample->push_back(pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z()));
  pcl::ModelCoefficients coefficients;
  pcl::PointIndices sample_inliers;
  if (sample->size() >= 3) {
    pcl::SACSegmentation<pcl::PointXYZ> sac;  // PCL seeds its RANSAC generator with a constant: deterministic
    sac.setOptimizeCoefficients(true);
    sac.setModelType(config.table_max_tilt_rad >= M_PI / 2 ? pcl::SACMODEL_PLANE : pcl::SACMODEL_PERPENDICULAR_PLANE);
    sac.setAxis(config.table_up_B.normalized().cast<float>());
    sac.setEpsAngle(config.table_max_tilt_rad);
    sac.setMethodType(pcl::SAC_RANSAC);
    sac.setDistanceThreshold(config.table_distance_m);
    sac.setMaxIterations(config.table_ransac_iterations);
    sac.setInputCloud(sample);
    sac.segment(sample_inliers, coefficients);
  }
  if (coefficients.values.size() != 4 || sample_inliers.indices.empty()) {
    *why = "RANSAC found no plane within " + std::to_string(config.table_max_tilt_rad * 180.0 / M_PI) + " deg of horizontal";
    return std::nullopt;
  }
  const Eigen::Vector4d abcd(coefficients.values[0], coefficients.values[1], coefficients.values[2], coefficients.values[3]);
  if (!abcd.allFinite() || std::abs(TablePlane{abcd.head<3>().normalized(), abcd[3] / abcd.head<3>().norm()}.Height(p_BC)) < 1e-6) {
    *why = "the plane RANSAC found passes through the camera";
    return std::nullopt;
  }
  return OrientedTablePlane(abcd, p_BC);
}

std::vector<float> PointHeights(const std::vector<Eigen::Vector3f>& points, const TablePlane& table) {
  std::vector<float> height(points.size());
  const Eigen::Vector3f n = table.normal_B.cast<float>();
  const float d = static_cast<float>(table.offset_m);
  for (std::size_t i = 0; i < points.size(); ++i) height[i] = n.dot(points[i]) + d;
  return height;
}

std::vector<Eigen::Vector3f> TableOutline(const std::vector<Eigen::Vector3f>& points, const std::vector<float>& height,
                                          const std::vector<int>& pixels, const CameraIntrinsics& k,
                                          const TablePlane& table, const SegmentationConfig& config) {
  DECLUTTER_THROW_UNLESS(height.size() == points.size() && pixels.size() == points.size(), height.size(), pixels.size(),
                         points.size());
  const Eigen::Vector3f n = table.normal_B.cast<float>();
  std::vector<int> row_min(k.height, -1), row_max(k.height, -1), col_min(k.width, -1), col_max(k.width, -1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (std::abs(height[i]) > config.table_distance_m) continue;
    const int px = pixels[i];
    const int v = px / k.width, u = px % k.width;
    const int ii = static_cast<int>(i);
    if (row_min[v] < 0) row_min[v] = ii;  // points come in pixel order: the first of a row has the smallest u
    row_max[v] = ii;
    if (col_min[u] < 0) col_min[u] = ii;
    col_max[u] = ii;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr extremes(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<char> taken(points.size(), 0);
  const auto add = [&](int i) {
    if (i < 0 || taken[i]) return;
    taken[i] = 1;
    const Eigen::Vector3f q = points[i] - height[i] * n;  // onto the plane
    extremes->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  };
  for (int v = 0; v < k.height; ++v) add(row_min[v]), add(row_max[v]);
  for (int u = 0; u < k.width; ++u) add(col_min[u]), add(col_max[u]);
  std::vector<Eigen::Vector3f> outline;
  if (extremes->empty()) return outline;
  pcl::PointCloud<pcl::PointXYZ> hull_cloud;
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setDimension(2);
  hull.setInputCloud(extremes);
  std::vector<pcl::Vertices> polygons;
  hull.reconstruct(hull_cloud, polygons);
  outline.reserve(hull_cloud.size());
  for (const auto& p : hull_cloud) outline.emplace_back(p.x, p.y, p.z);
  return outline;
}

std::vector<Eigen::Vector3d> CounterClockwiseOutline(const std::vector<Eigen::Vector3f>& hull, const TablePlane& table) {
  std::vector<Eigen::Vector3d> outline;
  for (const auto& p : hull) outline.emplace_back(p.x(), p.y(), p.z());
  Eigen::Vector3d area = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < outline.size(); ++i) area += outline[i].cross(outline[(i + 1) % outline.size()]);
  if (area.dot(table.normal_B) < 0) std::reverse(outline.begin(), outline.end());
  return outline;
}

std::vector<int> PointsAboveTable(const std::vector<Eigen::Vector3f>& points, const std::vector<float>& height,
                                  const std::vector<Eigen::Vector3f>& outline, const Eigen::Vector3d& p_BC,
                                  const SegmentationConfig& config) {
  std::vector<int> candidates;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (height[i] >= config.min_object_height_m && height[i] <= config.max_object_height_m) candidates.push_back(static_cast<int>(i));
  std::vector<int> above;  // indices into points
  if (candidates.empty() || outline.size() < 3) return above;
  pcl::PointCloud<pcl::PointXYZ>::Ptr hull_cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : outline) hull_cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::PointCloud<pcl::PointXYZ>::Ptr cand_cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cand_cloud->reserve(candidates.size());
  for (int i : candidates) cand_cloud->push_back(pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z()));
  pcl::ExtractPolygonalPrismData<pcl::PointXYZ> prism;
  prism.setInputCloud(cand_cloud);
  prism.setInputPlanarHull(hull_cloud);
  prism.setViewPoint(static_cast<float>(p_BC.x()), static_cast<float>(p_BC.y()), static_cast<float>(p_BC.z()));
  // The candidates are already within the height limits; the prism's own limits, measured from the
  // hull's fitted plane, are widened by the inlier distance so they never cut them again.
  prism.setHeightLimits(config.min_object_height_m - config.table_distance_m,
                        config.max_object_height_m + config.table_distance_m);
  pcl::PointIndices inside;
  prism.segment(inside);
  above.reserve(inside.indices.size());
  for (int j : inside.indices) above.push_back(candidates[j]);
  std::sort(above.begin(), above.end());
  return above;
}

namespace {

/// VCCS's output for the points above the table.
struct Supervoxels {
  std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr> clusters;  ///< by supervoxel label
  std::multimap<std::uint32_t, std::uint32_t> adjacency;                     ///< label -> adjacent labels
  pcl::PointCloud<pcl::PointXYZL>::Ptr labeled;   ///< per point of `above`: its label (LCCP relabels it)
  std::vector<std::uint32_t> sv_of_point;         ///< per point of `above`: its supervoxel label
};

/// VCCS supervoxels of the points `above` (colour from the frame's RGB where present, grey otherwise).
Supervoxels ExtractSupervoxels(const DepthFrame& frame, const std::vector<Eigen::Vector3f>& points,
                               const std::vector<int>& pixels, const std::vector<int>& above,
                               const SegmentationConfig& config) {
  pcl::PointCloud<pcl::PointXYZRGBA>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZRGBA>);
  cloud->reserve(above.size());
  const bool has_rgb = !frame.rgb.empty();
  for (int i : above) {
    pcl::PointXYZRGBA p;
    p.x = points[i].x();
    p.y = points[i].y();
    p.z = points[i].z();
    const int px = pixels[i];
    p.r = has_rgb ? frame.rgb[3 * px] : 128;
    p.g = has_rgb ? frame.rgb[3 * px + 1] : 128;
    p.b = has_rgb ? frame.rgb[3 * px + 2] : 128;
    p.a = 255;
    cloud->push_back(p);
  }
  pcl::SupervoxelClustering<pcl::PointXYZRGBA> vccs(static_cast<float>(config.voxel_resolution_m),
                                                    static_cast<float>(config.seed_resolution_m));
  vccs.setUseSingleCameraTransform(false);  // the cloud is in B, not in a camera frame
  vccs.setColorImportance(static_cast<float>(config.color_importance));
  vccs.setSpatialImportance(static_cast<float>(config.spatial_importance));
  vccs.setNormalImportance(static_cast<float>(config.normal_importance));
  vccs.setInputCloud(cloud);
  Supervoxels sv;
  vccs.extract(sv.clusters);
  vccs.getSupervoxelAdjacency(sv.adjacency);
  sv.labeled = vccs.getLabeledCloud();
  sv.sv_of_point.resize(sv.labeled->size());
  for (std::size_t j = 0; j < sv.labeled->size(); ++j) sv.sv_of_point[j] = (*sv.labeled)[j].label;
  return sv;
}

/// LCCP segments of the supervoxels, as segment key -> indices into `above` (see AboveTableSegments).
std::map<std::uint32_t, std::vector<int>> LccpSegments(Supervoxels* sv, std::size_t num_above, const SegmentationConfig& config) {
  // LCCP over the supervoxels, in canonical order (perception/lccp.h: PCL's LCCPSegmentation orders
  // its graph by heap addresses; VCCS itself is deterministic).
  std::map<std::uint32_t, std::uint32_t> segment_of_sv;
  if (!sv->clusters.empty()) segment_of_sv = LccpSegment(sv->clusters, sv->adjacency, LccpParamsFrom(config));
  const pcl::PointCloud<pcl::PointXYZL>& labeled = *sv->labeled;
  DECLUTTER_DEMAND(labeled.size() == num_above, labeled.size(), num_above);
  std::map<std::uint32_t, std::vector<int>> by_label;
  for (std::size_t j = 0; j < labeled.size(); ++j) {
    const auto it = segment_of_sv.find(labeled[j].label);  // label 0: no supervoxel
    by_label[it == segment_of_sv.end() ? 0 : it->second].push_back(static_cast<int>(j));
  }
  // Every segment keyed by its first point (ascending), so that objects keep their order whatever
  // the segment numbers.
  std::map<std::uint32_t, std::vector<int>> segments;
  for (auto& [label, members] : by_label) segments[label == 0 ? 0 : static_cast<std::uint32_t>(members.front()) + 1] = std::move(members);
  return segments;
}

/// Per point of `above`: its supervoxel's normal is within top_max_tilt_rad of the table normal.
std::vector<char> FlatPoints(const Supervoxels& sv, const TablePlane& table, const SegmentationConfig& config) {
  const Eigen::Vector3f n = table.normal_B.cast<float>();
  const float cos_tilt = static_cast<float>(std::cos(config.top_max_tilt_rad));
  std::map<std::uint32_t, char> flat_sv;
  for (const auto& [label, cluster] : sv.clusters) {
    const Eigen::Vector3f normal(cluster->normal_.normal_x, cluster->normal_.normal_y, cluster->normal_.normal_z);
    flat_sv[label] = normal.allFinite() && std::abs(normal.dot(n)) >= cos_tilt * normal.norm();
  }
  std::vector<char> flat_point(sv.sv_of_point.size(), 0);
  for (std::size_t j = 0; j < sv.sv_of_point.size(); ++j) {
    const auto it = flat_sv.find(sv.sv_of_point[j]);
    flat_point[j] = it != flat_sv.end() && it->second;
  }
  return flat_point;
}

}  // namespace

AboveTableSegments SegmentAboveTable(const DepthFrame& frame, const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<float>& height, const std::vector<int>& pixels,
                                     const std::vector<int>& above, const TablePlane& table,
                                     const SegmentationConfig& config) {
  AboveTableSegments out;
  double t0 = 0;
  if (!above.empty()) {
    t0 = ThreadCpuMs();
    Supervoxels sv = ExtractSupervoxels(frame, points, pixels, above, config);
    out.num_supervoxels = static_cast<int>(sv.clusters.size());
    out.supervoxels_ms = MsSince(t0);

    t0 = ThreadCpuMs();
    out.segments = LccpSegments(&sv, above.size(), config);
    out.num_lccp_segments = static_cast<int>(out.segments.size()) - (out.segments.count(0) ? 1 : 0);
    out.flat_point = FlatPoints(sv, table, config);
    if (config.split_multi_top && !sv.clusters.empty()) {
      std::vector<TopSurface> tops =
          FindTops(sv.clusters, sv.adjacency, sv.sv_of_point, points, height, above, table, frame, config);
      if (config.find_ledges) {
        std::vector<TopSurface> ledges = FindLedges(frame.intrinsics, pixels, above, points, height, tops, table, config);
        out.num_ledges = static_cast<int>(ledges.size());
        for (auto& l : ledges) {
          for (int j : l.members) out.flat_point[j] = 1;  // a ledge is a top of its own for the fragment merge
          tops.push_back(std::move(l));
        }
      }
      out.num_split_segments = SplitMultiTopSegments(tops, points, height, above, table, frame, config, &out.segments);
    }
    out.lccp_ms = MsSince(t0);
  }
  // The pieces of a top that an object on it splits are joined first, so that a side fragment
  // running along the whole object (past the object on it) finds it as one footprint.
  if (config.merge_occluded_tops) {
    t0 = ThreadCpuMs();
    out.num_joined_top_pieces = MergeOccludedTops(points, height, above, out.flat_point, table, frame, config, &out.segments);
    out.lccp_ms += MsSince(t0);
  }
  if (config.merge_side_fragments) {
    t0 = ThreadCpuMs();
    out.num_merged_fragments = MergeSideFragments(points, height, above, out.flat_point, table, config, &out.segments);
    out.lccp_ms += MsSince(t0);
  }
  return out;
}

void BuildObjects(const DepthFrame& frame, const std::vector<Eigen::Vector3f>& points, const std::vector<int>& pixels_of_points,
                  const std::vector<int>& above, std::map<std::uint32_t, std::vector<int>> segments,
                  const TablePlane& table, const SegmentationConfig& config, SegmentationResult* r) {
  const CameraIntrinsics& k = frame.intrinsics;
  std::vector<char> votes, scratch;
  if (config.clean_edges || config.snap_side_points) votes = VotingPixels(frame, config, pixels_of_points);
  if (config.clean_edges) r->num_edge_points_removed = CleanSegmentEdges(k, pixels_of_points, above, votes, config, &segments);
  if (config.snap_side_points) scratch.assign(frame.size(), 0);
  for (const auto& [label, members] : segments) {
    if (label == 0 || static_cast<int>(members.size()) < config.min_points_per_object) {
      DroppedSegment s;
      s.segment_key = static_cast<int>(label);
      s.num_points = static_cast<int>(members.size());
      for (int j : members) {
        s.centroid_B += points[above[j]].cast<double>();
        s.pixels.push_back(pixels_of_points[above[j]]);
      }
      s.centroid_B /= static_cast<double>(members.size());
      s.reason = "too small";
      r->dropped.push_back(std::move(s));
      continue;
    }
    std::vector<Eigen::Vector3d> object_points;
    std::vector<int> pixels;
    object_points.reserve(members.size());
    pixels.reserve(members.size());
    for (int j : members) {
      object_points.push_back(points[above[j]].cast<double>());
      pixels.push_back(pixels_of_points[above[j]]);
    }
    if (config.snap_side_points)
      r->num_side_points_snapped += SnapSidePoints(k, pixels, votes, table, config, &scratch, &object_points);
    try {
      r->scene.objects.push_back(MakeTabletopObject(ObjectId(static_cast<std::int32_t>(r->scene.objects.size())),
                                                   object_points, table));
    } catch (const DegenerateSegment& e) {
      // Points that span no object (a sliver on one line, a flat hull): dropped like a too small
      // segment, with the reason, instead of ending the caller's run.
      DroppedSegment s;
      s.segment_key = static_cast<int>(label);
      s.num_points = static_cast<int>(object_points.size());
      for (const auto& p : object_points) s.centroid_B += p;
      s.centroid_B /= static_cast<double>(std::max<std::size_t>(1, object_points.size()));
      s.pixels = std::move(pixels);
      s.reason = e.what();
      r->dropped.push_back(std::move(s));
      continue;
    }
    r->object_pixels.push_back(std::move(pixels));
  }
}

// ---------------------------------------------------------------------------------------------------
// The pipeline
// ---------------------------------------------------------------------------------------------------

namespace {

/// Why a frame cannot be segmented at all (kEmptyFrame, kInvalidFrame), or nullopt.
std::optional<std::pair<PerceptionStatus, std::string>> CheckFrame(const DepthFrame& frame) {
  const CameraIntrinsics& k = frame.intrinsics;
  if (k.width <= 0 || k.height <= 0 || frame.depth_m.empty())
    return std::make_pair(PerceptionStatus::kEmptyFrame,
                          "the frame has no pixels (" + std::to_string(k.width) + " x " + std::to_string(k.height) + ", " +
                              std::to_string(frame.depth_m.size()) + " depth values)");
  if (frame.depth_m.size() != frame.size() || (!frame.rgb.empty() && frame.rgb.size() != 3 * frame.size()) ||
      !(k.fx > 0) || !(k.fy > 0))
    return std::make_pair(PerceptionStatus::kInvalidFrame,
                          "depth has " + std::to_string(frame.depth_m.size()) + " values and rgb " +
                              std::to_string(frame.rgb.size()) + " bytes for a " + std::to_string(k.width) + " x " +
                              std::to_string(k.height) + " frame (fx " + std::to_string(k.fx) + ", fy " + std::to_string(k.fy) + ")");
  return std::nullopt;
}

}  // namespace

SegmentationResult SegmentTabletop(const DepthFrame& frame, const SegmentationConfig& config) {
  ValidateConfig(config, "SegmentationConfig");
  const double t_start = ThreadCpuMs();
  const auto wall_start = std::chrono::steady_clock::now();
  SegmentationResult r;
  if (const auto bad = CheckFrame(frame)) return Fail(std::move(r), bad->first, bad->second);

  // 1. Points in B.
  double t0 = ThreadCpuMs();
  std::vector<Eigen::Vector3f> points;
  FrameToPoints(frame, config, &points, &r.input_pixels);
  r.times.points_ms = MsSince(t0);
  if (points.empty())
    return Fail(std::move(r), PerceptionStatus::kNoValidDepth,
                "no pixel has a finite depth in [" + std::to_string(config.min_range_m) + ", " +
                    std::to_string(config.max_range_m) + "] m");
  const Eigen::Vector3d p_BC = frame.X_BC.translation();

  // 2. Table plane, 3. heights above it.
  t0 = ThreadCpuMs();
  std::string why;
  const std::optional<TablePlane> plane = FitTablePlane(points, p_BC, config, &why);
  r.times.plane_ms = MsSince(t0);
  if (!plane) return Fail(std::move(r), PerceptionStatus::kNoTable, why);
  const TablePlane table = *plane;
  r.scene.table = table;
  const std::vector<float> height = PointHeights(points, table);
  r.num_table_inliers = static_cast<int>(
      std::count_if(height.begin(), height.end(), [&](float h) { return std::abs(h) <= config.table_distance_m; }));
  if (r.num_table_inliers < 3 || r.num_table_inliers < config.table_min_fraction * points.size())
    return Fail(std::move(r), PerceptionStatus::kNoTable,
                "the best plane holds " + std::to_string(r.num_table_inliers) + " of " + std::to_string(points.size()) +
                    " points, fewer than table_min_fraction " + std::to_string(config.table_min_fraction));

  // 4. Table outline.
  t0 = ThreadCpuMs();
  const std::vector<Eigen::Vector3f> outline = TableOutline(points, height, r.input_pixels, frame.intrinsics, table, config);
  r.times.hull_ms = MsSince(t0);
  if (outline.size() < 3) return Fail(std::move(r), PerceptionStatus::kNoTable, "the table inliers have a degenerate outline");
  r.scene.table_hull_B = CounterClockwiseOutline(outline, table);

  // 5. Points above the table, inside its outline.
  t0 = ThreadCpuMs();
  const std::vector<int> above = PointsAboveTable(points, height, outline, p_BC, config);
  r.num_above_table = static_cast<int>(above.size());
  r.times.prism_ms = MsSince(t0);

  // 6. Segments.
  AboveTableSegments s = SegmentAboveTable(frame, points, height, r.input_pixels, above, table, config);
  r.num_supervoxels = s.num_supervoxels;
  r.num_lccp_segments = s.num_lccp_segments;
  r.num_ledges = s.num_ledges;
  r.num_split_segments = s.num_split_segments;
  r.num_joined_top_pieces = s.num_joined_top_pieces;
  r.num_merged_fragments = s.num_merged_fragments;
  r.times.supervoxels_ms = s.supervoxels_ms;
  r.times.lccp_ms = s.lccp_ms;

  // 7. Objects.
  t0 = ThreadCpuMs();
  BuildObjects(frame, points, r.input_pixels, above, std::move(s.segments), table, config, &r);
  r.times.objects_ms = MsSince(t0);
  r.times.total_ms = MsSince(t_start);
  r.times.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace declutter::perception
