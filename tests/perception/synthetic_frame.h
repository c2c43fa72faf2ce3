#pragma once
// Test helper: an analytic ray caster that renders a sim::Scene (boxes, cylinders, the table top, the
// floor) into a DepthFrame with ground-truth labels, plus Kinect-like noise (Nguyen et al. 2012 lateral
// and axial noise, 1/8-pixel disparity quantisation, docs/facts/kinect.md). It stands in for the simulator's
// renderer only in the pipeline's unit tests; the acceptance tests use the real renderer.

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "common/rng.h"
#include "perception/depth_frame.h"
#include "sim/scene.h"

namespace declutter::testing {

/// Camera optical frame in B from a mount (position, look-at, image-up).
inline Eigen::Isometry3d CameraPoseFromMount(const CameraMountSpec& mount) {
  const Eigen::Vector3d z = (mount.look_at_m - mount.position_m).normalized();
  const Eigen::Vector3d y = (-(mount.image_up_m - mount.image_up_m.dot(z) * z)).normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = mount.position_m;
  return X;
}

/// Ray parameter of the first hit of o + t d (t > 0) with an object in its body frame, if any.
inline std::optional<double> HitObject(const sim::SceneObject& obj, const Eigen::Vector3d& o_B, const Eigen::Vector3d& d_B) {
  const Eigen::Isometry3d X_OB = obj.X_BO().inverse();
  const Eigen::Vector3d o = X_OB * o_B, d = X_OB.linear() * d_B;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (obj.shape == sim::ShapeType::kBox) {
    double t0 = -kInf, t1 = kInf;
    for (int i = 0; i < 3; ++i) {
      const double h = 0.5 * obj.size_m[i];
      if (std::abs(d[i]) < 1e-15) {
        if (std::abs(o[i]) > h) return std::nullopt;
        continue;
      }
      double a = (-h - o[i]) / d[i], b = (h - o[i]) / d[i];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 > t1 || t1 <= 0) return std::nullopt;
    return t0 > 0 ? t0 : t1;
  }
  // Cylinder along the body z axis.
  const double r = obj.radius_m, h = 0.5 * obj.height_m;
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = 2 * (o.x() * d.x() + o.y() * d.y()), c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      for (double t : {(-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a)})
        if (t > 0 && std::abs(o.z() + t * d.z()) <= h) best = std::min(best, t);
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (double zc : {-h, h}) {
      const double t = (zc - o.z()) / d.z();
      const Eigen::Vector2d q = o.head<2>() + t * d.head<2>();
      if (t > 0 && q.squaredNorm() <= r * r) best = std::min(best, t);
    }
  }
  if (best == kInf) return std::nullopt;
  return best;
}

/// Renders `scene` seen from `mount` (default: the scene's world camera). With `noise_seed`, adds axial
/// Gaussian noise and disparity quantisation drawn from an Rng seeded with it.
inline perception::DepthFrame RayCastFrame(const sim::Scene& scene, std::optional<std::uint64_t> noise_seed,
                                           std::optional<CameraMountSpec> mount = std::nullopt) {
  perception::DepthFrame f;
  f.X_BC = CameraPoseFromMount(mount ? *mount : scene.world.camera);
  f.depth_m.assign(f.size(), std::numeric_limits<float>::quiet_NaN());
  f.labels.assign(f.size(), perception::kLabelNothing);
  const Eigen::Vector3d o = f.X_BC.translation();
  const TableSpec& table = scene.world.table;
  Rng rng(noise_seed.value_or(0));
  for (int v = 0; v < f.intrinsics.height; ++v) {
    for (int u = 0; u < f.intrinsics.width; ++u) {
      const Eigen::Vector3d d_C((u - f.intrinsics.cx) / f.intrinsics.fx, (v - f.intrinsics.cy) / f.intrinsics.fy, 1.0);
      const Eigen::Vector3d d = f.X_BC.linear() * d_C;  // t along d is the planar depth z_C
      double best = std::numeric_limits<double>::infinity();
      std::int32_t label = perception::kLabelNothing;
      if (std::abs(d.z()) > 1e-12) {
        const double t_table = (table.top_z_m - o.z()) / d.z();
        const Eigen::Vector3d p = o + t_table * d;
        if (t_table > 0 && table.Contains(p.x(), p.y())) best = t_table, label = perception::kLabelTable;
        const double t_floor = (scene.world.floor_z_m - o.z()) / d.z();
        if (t_floor > 0 && t_floor < best) best = t_floor, label = perception::kLabelNothing;
      }
      for (const sim::SceneObject& obj : scene.objects) {
        const auto t = HitObject(obj, o, d);
        if (t && *t < best) best = *t, label = obj.id.value();
      }
      const std::size_t i = static_cast<std::size_t>(v) * f.intrinsics.width + u;
      if (!std::isfinite(best)) continue;
      f.depth_m[i] = static_cast<float>(best);
      f.labels[i] = label;
    }
  }
  if (!noise_seed) return f;
  // Lateral noise: each pixel measures the clean depth of a pixel displaced by N(0, 0.8^2) px in u
  // and v (labels stay); then axial noise and 1/8-px disparity quantisation.
  const std::vector<float> clean = f.depth_m;
  const double fb = f.intrinsics.fx * 0.075;  // 7.5 cm baseline
  for (int v = 0; v < f.intrinsics.height; ++v) {
    for (int u = 0; u < f.intrinsics.width; ++u) {
      const int su = std::clamp(u + static_cast<int>(std::lround(rng.Normal(0.0, 0.8))), 0, f.intrinsics.width - 1);
      const int sv = std::clamp(v + static_cast<int>(std::lround(rng.Normal(0.0, 0.8))), 0, f.intrinsics.height - 1);
      double z = clean[static_cast<std::size_t>(sv) * f.intrinsics.width + su];
      const std::size_t i = static_cast<std::size_t>(v) * f.intrinsics.width + u;
      if (!std::isfinite(z)) {
        f.depth_m[i] = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      z += rng.Normal(0.0, 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4));
      z = fb / (std::round(fb / z * 8.0) / 8.0);
      f.depth_m[i] = static_cast<float>(z);
    }
  }
  f.metadata = {{"renderer", "tests/perception/synthetic_frame.h ray caster"}, {"noise", noise_seed.has_value()}};
  return f;
}

/// A box standing upright on the table at (x, y) with yaw [rad].
inline sim::SceneObject Box(int id, double x, double y, Eigen::Vector3d size_m, double yaw_rad = 0.0, double base_z_m = 0.0) {
  sim::SceneObject o;
  o.id = ObjectId(id);
  o.shape = sim::ShapeType::kBox;
  o.size_m = size_m;
  o.position_m = Eigen::Vector3d(x, y, base_z_m + 0.5 * size_m.z());
  o.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return o;
}

/// An upright cylinder standing on the table at (x, y).
inline sim::SceneObject Cylinder(int id, double x, double y, double radius_m, double height_m) {
  sim::SceneObject o;
  o.id = ObjectId(id);
  o.shape = sim::ShapeType::kCylinder;
  o.radius_m = radius_m;
  o.height_m = height_m;
  o.position_m = Eigen::Vector3d(x, y, 0.5 * height_m);
  return o;
}

}  // namespace declutter::testing
