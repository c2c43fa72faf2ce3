#include "planning/object_geometry.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/error.h"
#include "common/json_reader.h"
#include "perception/polygon_2d.h"
#include "planning/convex.h"

namespace declutter::planning {
namespace {

std::string Fmt(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), format, a, b, c, d);
  return buf;
}

Eigen::Vector2d Perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }

// Extents of `poly` along the orthonormal axes (a, Perp(a)): min and max per axis.
void AxisExtents(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& a, Eigen::Vector2d* lo,
                 Eigen::Vector2d* hi) {
  const Eigen::Vector2d b = Perp(a);
  *lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  for (const auto& p : poly) {
    const Eigen::Vector2d q(a.dot(p), b.dot(p));
    *lo = lo->cwiseMin(q);
    *hi = hi->cwiseMax(q);
  }
}

// Gripper orientation: z_G = -n (approach down), x_G = `x` (horizontal), y_G = z x x.
Eigen::Matrix3d VerticalGripperRotation(const Eigen::Vector3d& x, const Eigen::Vector3d& n) {
  Eigen::Matrix3d R;
  const Eigen::Vector3d z = -n;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

}  // namespace

void ObjectGeometryConfig::CheckRelations(const ObjectGeometryConfig& c, const ConfigPath& where) {
  if (!(c.push_min_gap_m <= c.push_gap_m))
    where.Fail("push_min_gap_m", "must be in [0, push_gap_m] (got " + std::to_string(c.push_min_gap_m) + ")");
  if (!(c.push_limit_m / c.push_step_m <= 10000))
    where.Fail("push_step_m", "gives more than 10000 steps (got " + std::to_string(c.push_step_m) + ")");
}

TableFrame::TableFrame(const perception::TablePlane& plane) : normal_B(plane.normal_B.normalized()), offset_m(plane.offset_m) {
  DECLUTTER_THROW_UNLESS(plane.normal_B.norm() > 0.5, "TableFrame: table normal must be unit length", plane.normal_B.norm());
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - normal_B.x() * normal_B;
  if (x.norm() < 0.1) x = Eigen::Vector3d::UnitY() - normal_B.y() * normal_B;
  e1_B = x.normalized();
  e2_B = normal_B.cross(e1_B);
}

namespace {

// 2-D PCA of the footprint: the second moments of the convex region the projected points cover
// (uniform density), so that uneven sampling (visible side faces, distance to the camera) does not
// tilt the axes. A footprint without area falls back to the points' moments.
Eigen::Matrix2d FootprintCovariance(const std::vector<Eigen::Vector2d>& footprint, double footprint_area_m2,
                                    const std::vector<Eigen::Vector3d>& src, const TableFrame& table) {
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  if (footprint.size() >= 3 && footprint_area_m2 > 0) {
    const Eigen::Vector2d o = footprint[0];
    Eigen::Vector2d first = Eigen::Vector2d::Zero();
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
    for (std::size_t i = 1; i + 1 < footprint.size(); ++i) {
      const Eigen::Vector2d p1 = footprint[i] - o, p2 = footprint[i + 1] - o;
      const double area = 0.5 * (p1.x() * p2.y() - p1.y() * p2.x());
      const Eigen::Vector2d sum = p1 + p2;  // the fan's apex is the origin
      first += area * sum / 3.0;
      second += area / 12.0 * (p1 * p1.transpose() + p2 * p2.transpose() + sum * sum.transpose());
    }
    const Eigen::Vector2d c = first / footprint_area_m2;
    cov = second / footprint_area_m2 - c * c.transpose();
  } else {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : src) mean += table.To2d(p);
    mean /= static_cast<double>(src.size());
    for (const auto& p : src) {
      const Eigen::Vector2d d = table.To2d(p) - mean;
      cov += d * d.transpose();
    }
  }
  return cov;
}

}  // namespace

ObjectFrame ComputeObjectFrame(const perception::TabletopObject& object, const TableFrame& table,
                               const ObjectGeometryConfig& config) {
  const auto& src = object.points_B.empty() ? object.hull.vertices : object.points_B;
  DECLUTTER_THROW_UNLESS(!src.empty(), "ComputeObjectFrame: object has neither points nor hull", object.id);
  ObjectFrame f;
  // Footprint and heights from the hull and the points together.
  std::vector<Eigen::Vector2d> flat;
  f.top_height_m = -std::numeric_limits<double>::infinity();
  f.bottom_height_m = std::numeric_limits<double>::infinity();
  for (const auto* set : {&object.hull.vertices, &object.points_B}) {
    for (const auto& p : *set) {
      flat.push_back(table.To2d(p));
      f.top_height_m = std::max(f.top_height_m, table.Height(p));
    }
  }
  for (const auto& p : src) f.bottom_height_m = std::min(f.bottom_height_m, table.Height(p));
  // The top for grasp and push heights: the object's bounding box top where perception (or the
  // ground truth) gave one, which is robust to the sensor's outliers; the highest measured point
  // can lie centimetres above the true top on a noisy Kinect frame and put the fingers above it.
  if (object.box.extents_m.z() > 0) {
    const Eigen::Vector3d top_B = object.box.center_B + 0.5 * object.box.extents_m.z() * object.box.axes_B.col(2);
    f.top_height_m = std::min(f.top_height_m, table.Height(top_B));
  }
  f.footprint = perception::ConvexHull2d(flat);
  f.footprint_area_m2 = f.footprint.size() >= 3 ? perception::PolygonArea(f.footprint) : 0.0;
  if (f.footprint.empty()) f.footprint = {flat.front()};

  const Eigen::Matrix2d cov = FootprintCovariance(f.footprint, f.footprint_area_m2, src, table);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const double l1 = eig.eigenvalues()(1), l2 = eig.eigenvalues()(0);
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();
  bool prefer_longer_side = false;
  if (l1 > 1e-12 && (l1 - l2) / l1 >= config.pca_min_anisotropy) {
    axis = eig.eigenvectors().col(1).normalized();
    f.direction_rule = "pca";
  } else {
    // Ill-defined PCA: minimum-area bounding rectangle of the footprint; round tops keep e1.
    double best_area = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < f.footprint.size() + 1 && f.footprint.size() >= 3; ++i) {
      const Eigen::Vector2d e = f.footprint[(i + 1) % f.footprint.size()] - f.footprint[i];
      if (e.norm() < 1e-9) continue;
      Eigen::Vector2d lo, hi;
      AxisExtents(f.footprint, e.normalized(), &lo, &hi);
      const double area = (hi - lo).prod();
      if (area < best_area * (1 - 1e-9)) best_area = area, axis = e.normalized();
    }
    const bool round = !(best_area < std::numeric_limits<double>::infinity()) ||
                       f.footprint_area_m2 < config.round_fill_ratio * best_area;
    if (round) {
      axis = Eigen::Vector2d::UnitX();
      f.direction_rule = "round_default";
    } else {
      f.direction_rule = "min_area_rectangle";
      prefer_longer_side = true;
    }
  }
  // Canonical choice among the rectangle's sides and signs.
  Eigen::Vector2d lo, hi;
  AxisExtents(f.footprint, axis, &lo, &hi);
  if (prefer_longer_side) {
    const Eigen::Vector2d ext = hi - lo;
    const bool swap = ext.y() > ext.x() + 1e-3 ||
                      (std::abs(ext.y() - ext.x()) <= 1e-3 && std::abs(Perp(axis).x()) > std::abs(axis.x()) + 1e-9);
    if (swap) axis = Perp(axis);
  }
  // Sign: within 90 degrees of the reference 30 degrees from e1 towards e2, so that the boundary
  // (axes at 120 degrees) is away from the axis-aligned and diagonal orientations scenes favour and
  // a few degrees of noise do not flip dir1 and dir2.
  const Eigen::Vector2d reference(std::cos(M_PI / 6), std::sin(M_PI / 6));
  if (axis.dot(reference) < 0) axis = -axis;
  AxisExtents(f.footprint, axis, &lo, &hi);
  f.extents_m = hi - lo;
  const Eigen::Vector2d c_ab = 0.5 * (lo + hi);
  const Eigen::Vector2d center2 = c_ab.x() * axis + c_ab.y() * Perp(axis);
  f.center_B = table.To3d(center2, 0.0);
  const Eigen::Vector3d d1 = table.Dir3d(axis), d3 = table.Dir3d(Perp(axis));
  f.directions_B = {d1, -d1, d3, -d3};
  return f;
}

namespace {

// The grasp closing along `x` (in the table plane) across `closing_extent`, with the TCP over the
// frame's centre moved by `slide_m` along the fingers' depth axis y_G.
GraspGeometry GraspAlong(const ObjectFrame& f, const TableFrame& table, const GripperModel& gripper,
                         const ObjectGeometryConfig& config, const Eigen::Vector3d& x, double closing_extent,
                         const std::string& label, double slide_m) {
  GraspGeometry g;
  g.closing_extent_m = closing_extent;
  double tcp_h = f.top_height_m - config.grasp_depth_below_top_m;
  std::string height_note = "";
  if (tcp_h < config.grasp_min_tcp_height_m) {
    tcp_h = config.grasp_min_tcp_height_m;
    height_note = " (raised to the lowest TCP height)";
  }
  g.X_BG.linear() = VerticalGripperRotation(x, table.normal_B);
  g.X_BG.translation() = f.center_B + tcp_h * table.normal_B + slide_m * g.X_BG.linear().col(1);
  g.X_BG_pregrasp = g.X_BG;
  g.X_BG_pregrasp.translation() -= config.pregrasp_distance_m * g.X_BG.linear().col(2);
  const double max_width = gripper.dimensions().opening_width_m - config.grasp_width_margin_m;
  const double pinch = f.top_height_m - tcp_h;
  if (g.closing_extent_m > max_width) {
    g.graspable = false;
    g.reason = Fmt("too wide: %.3f m across the fingers > opening %.3f m - margin %.3f m", g.closing_extent_m,
                   gripper.dimensions().opening_width_m, config.grasp_width_margin_m);
  } else if (pinch < config.min_pinch_depth_m) {
    g.graspable = false;
    g.reason = Fmt("too low: top %.3f m above the table, fingers overlap it by %.3f m < %.3f m", f.top_height_m, pinch,
                   config.min_pinch_depth_m);
  } else {
    g.graspable = true;
    g.reason = "closing across " + label + Fmt(" (%.3f m), TCP %.3f m above the table", g.closing_extent_m, tcp_h) +
               height_note + (slide_m != 0 ? Fmt(", slid %.3f m along the fingers", slide_m) : std::string());
  }
  return g;
}

}  // namespace

GraspGeometry ComputeGrasp(const ObjectFrame& f, const TableFrame& table, const GripperModel& gripper,
                           const ObjectGeometryConfig& config) {
  const bool across_dir3 = f.extents_m.y() <= f.extents_m.x();
  return GraspAlong(f, table, gripper, config, across_dir3 ? f.directions_B[2] : f.directions_B[0],
                    across_dir3 ? f.extents_m.y() : f.extents_m.x(), across_dir3 ? "dir3" : "dir1", 0.0);
}

std::vector<GraspGeometry> AlternativeGrasps(const ObjectFrame& f, const TableFrame& table, const GripperModel& gripper,
                                             const ObjectGeometryConfig& config) {
  std::vector<GraspGeometry> out;
  const double max_width = gripper.dimensions().opening_width_m - config.grasp_width_margin_m;
  const double depth = gripper.dimensions().finger_depth_m;
  auto add = [&](const Eigen::Vector3d& x, double closing, double along_fingers, const std::string& label, bool centred) {
    if (closing > max_width) return;
    // Slid along the fingers by up to half the difference between finger depth and object: the
    // fingers still cover the whole narrower of the two.
    const double reach = std::min(0.5 * std::abs(along_fingers - depth), config.grasp_max_slide_m);
    std::vector<double> slides;
    if (centred) slides.push_back(0.0);
    if (reach >= 0.002) slides.insert(slides.end(), {0.5 * reach, -0.5 * reach, reach, -reach});
    for (double s : slides) {
      GraspGeometry g = GraspAlong(f, table, gripper, config, x, closing, label, s);
      if (g.graspable) out.push_back(std::move(g));
    }
  };
  const bool across_dir3 = f.extents_m.y() <= f.extents_m.x();
  const Eigen::Vector3d x_default = across_dir3 ? f.directions_B[2] : f.directions_B[0];
  const Eigen::Vector3d x_other = across_dir3 ? f.directions_B[0] : f.directions_B[2];
  const double closing = across_dir3 ? f.extents_m.y() : f.extents_m.x();
  const double other = across_dir3 ? f.extents_m.x() : f.extents_m.y();
  add(x_default, closing, other, across_dir3 ? "dir3" : "dir1", false);
  add(x_other, other, closing, across_dir3 ? "dir1" : "dir3", true);
  if (f.direction_rule == "round_default") {
    // A round top is grasped alike at any yaw: four more, between the two axes.
    for (int k = 1; k < 8; k += 2) {
      const double a = k * M_PI / 8;
      const Eigen::Vector3d x = std::cos(a) * x_default + std::sin(a) * x_other;
      add(x, closing, other, Fmt("%.0f deg from ", a * 180 / M_PI) + (across_dir3 ? "dir3" : "dir1"), true);
    }
  }
  return out;
}

PushGeometry ComputePushStart(const ObjectFrame& f, int k, const TableFrame& table, const GripperModel& gripper,
                              const ObjectGeometryConfig& config, double gap_m) {
  DECLUTTER_THROW_UNLESS(k >= 0 && k < 4, "ComputePushStart: direction index", k);
  PushGeometry p;
  p.direction_B = f.directions_B[k];
  p.gap_m = gap_m < 0 ? config.push_gap_m : gap_m;
  const double back = 0.5 * f.ExtentAlong(k) + gripper.closed_half_width_m() + p.gap_m;
  const double tcp_h = std::max(f.top_height_m - config.push_cover_depth_m, config.push_min_tcp_height_m);
  p.X_BG_start.linear() = VerticalGripperRotation(p.direction_B, table.normal_B);
  p.X_BG_start.translation() = f.center_B - back * p.direction_B + tcp_h * table.normal_B;
  SetPushLength(0.0, "not set", config, &p);
  return p;
}

void SetPushLength(double length_m, const std::string& reason, const ObjectGeometryConfig& /*config*/, PushGeometry* p) {
  p->length_m = length_m;
  p->length_reason = reason;
  p->X_BG_end = p->X_BG_start;
  p->X_BG_end.translation() += (p->gap_m + length_m) * p->direction_B;
}

PushLengthChoice ChoosePushLength(const ObjectFrame& f, int k, const ObjectGeometryConfig& config,
                                  const std::function<bool(double)>& clear_after,
                                  const std::function<bool(double)>& on_table_after) {
  PushLengthChoice c;
  if (config.push_length_rule == PushLengthRule::kFixedMultiple) {
    c.length_m = std::min(config.push_fixed_multiple * f.ExtentAlong(k), config.push_limit_m);
    c.off_table = !on_table_after(c.length_m);
    c.reason = Fmt("fixed: %.2f x extent %.3f m", config.push_fixed_multiple, f.ExtentAlong(k));
    if (c.off_table) c.reason += " (leaves the table)";
    return c;
  }
  const int steps = static_cast<int>(std::ceil(config.push_limit_m / config.push_step_m - 1e-9));
  // From one step on: a push that moves nothing would only repeat the state it starts from.
  for (int i = 1; i <= steps; ++i) {
    const double s = std::min(i * config.push_limit_m / steps, config.push_limit_m);
    if (!on_table_after(s)) {
      c.length_m = s;
      c.off_table = true;
      c.reason = Fmt("leaves the table after %.3f m before its grasp is clear", s);
      return c;
    }
    if (clear_after(s)) {
      c.length_m = s;
      c.reason = Fmt("until clear: its grasp and the grasps it blocked are clear after %.3f m", s);
      return c;
    }
  }
  c.length_m = config.push_limit_m;
  c.reason = Fmt("never clear within the %.3f m limit", config.push_limit_m);
  return c;
}

}  // namespace declutter::planning
