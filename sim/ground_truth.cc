#include "sim/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace declutter::sim {
namespace {

// Samples the convex planar polygon `poly` (in order) on a grid of spacing `h`; keeps points whose
// face faces `eye` and that are not below `min_z`.
void SampleFace(const std::vector<Eigen::Vector3d>& poly, const Eigen::Vector3d& eye, double h, double min_z,
                std::vector<Eigen::Vector3d>* out) {
  const Eigen::Vector3d n = (poly[1] - poly[0]).cross(poly[2] - poly[0]).normalized();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : poly) c += p;
  c /= static_cast<double>(poly.size());
  if (n.dot(eye - c) <= 0) return;
  const Eigen::Vector3d u = (poly[1] - poly[0]).normalized();
  const Eigen::Vector3d v = n.cross(u);
  double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
  for (const auto& p : poly) {
    u0 = std::min(u0, u.dot(p - c)), u1 = std::max(u1, u.dot(p - c));
    v0 = std::min(v0, v.dot(p - c)), v1 = std::max(v1, v.dot(p - c));
  }
  const int nu = std::max(1, static_cast<int>(std::ceil((u1 - u0) / h)));
  const int nv = std::max(1, static_cast<int>(std::ceil((v1 - v0) / h)));
  for (int a = 0; a <= nu; ++a)
    for (int b = 0; b <= nv; ++b) {
      const Eigen::Vector3d p = c + (u0 + (u1 - u0) * a / nu) * u + (v0 + (v1 - v0) * b / nv) * v;
      bool inside = true;
      for (std::size_t k = 0; k < poly.size() && inside; ++k) {
        const Eigen::Vector3d e = poly[(k + 1) % poly.size()] - poly[k];
        inside = n.dot(e.cross(p - poly[k])) >= -1e-12;
      }
      if (inside && p.z() >= min_z - 1e-9) out->push_back(p);
    }
}

// The faces of a mesh built by TrueObjectMesh, as polygons (box: 6 quads; prism: 2 caps + sides).
std::vector<std::vector<Eigen::Vector3d>> Faces(const SceneObject& o, int sides) {
  const Eigen::Isometry3d X = o.X_BO();
  std::vector<std::vector<Eigen::Vector3d>> faces;
  if (o.shape == ShapeType::kBox) {
    const Eigen::Vector3d h = 0.5 * o.size_m;
    auto P = [&](int sx, int sy, int sz) { return X * Eigen::Vector3d(sx * h.x(), sy * h.y(), sz * h.z()); };
    faces = {{P(1, -1, -1), P(1, 1, -1), P(1, 1, 1), P(1, -1, 1)},   {P(-1, -1, -1), P(-1, -1, 1), P(-1, 1, 1), P(-1, 1, -1)},
             {P(-1, 1, -1), P(-1, 1, 1), P(1, 1, 1), P(1, 1, -1)},   {P(-1, -1, -1), P(1, -1, -1), P(1, -1, 1), P(-1, -1, 1)},
             {P(-1, -1, 1), P(1, -1, 1), P(1, 1, 1), P(-1, 1, 1)},   {P(-1, -1, -1), P(-1, 1, -1), P(1, 1, -1), P(1, -1, -1)}};
    return faces;
  }
  const double hz = 0.5 * o.height_m;
  std::vector<Eigen::Vector3d> top, bottom;
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * M_PI * k / sides;
    top.push_back(X * Eigen::Vector3d(o.radius_m * std::cos(a), o.radius_m * std::sin(a), hz));
    bottom.push_back(X * Eigen::Vector3d(o.radius_m * std::cos(a), o.radius_m * std::sin(a), -hz));
  }
  faces.push_back(top);
  faces.push_back(std::vector<Eigen::Vector3d>(bottom.rbegin(), bottom.rend()));
  for (int k = 0; k < sides; ++k) {
    const int m = (k + 1) % sides;
    faces.push_back({bottom[k], bottom[m], top[m], top[k]});
  }
  return faces;
}

}  // namespace

perception::TriangleMesh TrueObjectMesh(const SceneObject& o, int sides) {
  perception::TriangleMesh mesh;
  for (const auto& face : Faces(o, sides)) {
    const int base = static_cast<int>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), face.begin(), face.end());
    for (int k = 1; k + 1 < static_cast<int>(face.size()); ++k) mesh.triangles.emplace_back(base, base + k, base + k + 1);
  }
  // Merge duplicated corners so that the mesh is closed.
  perception::TriangleMesh merged;
  std::vector<int> map(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    int found = -1;
    for (std::size_t j = 0; j < merged.vertices.size() && found < 0; ++j)
      if ((merged.vertices[j] - mesh.vertices[i]).norm() < 1e-12) found = static_cast<int>(j);
    if (found < 0) {
      found = static_cast<int>(merged.vertices.size());
      merged.vertices.push_back(mesh.vertices[i]);
    }
    map[i] = found;
  }
  for (const auto& t : mesh.triangles) merged.triangles.emplace_back(map[t[0]], map[t[1]], map[t[2]]);
  return merged;
}

perception::TabletopScene GroundTruthTabletopScene(const Scene& scene, const GroundTruthConfig& config) {
  ValidateConfig(config, "GroundTruthConfig");
  const TableSpec& t = scene.world.table;
  perception::TabletopScene out;
  out.table.normal_B = Eigen::Vector3d::UnitZ();
  out.table.offset_m = -t.top_z_m;
  const Eigen::Vector2d h = 0.5 * t.size_m;
  for (const auto& s : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)})
    out.table_hull_B.emplace_back(t.center_m.x() + s.x() * h.x(), t.center_m.y() + s.y() * h.y(), t.top_z_m);
  const Eigen::Vector3d eye = scene.world.camera.position_m;
  for (const auto& o : scene.objects) {
    DECLUTTER_THROW_UNLESS(o.id.valid(), "GroundTruthTabletopScene: object id must be >= 0", o.id);
    perception::TabletopObject obj;
    obj.id = o.id;
    obj.hull = TrueObjectMesh(o, config.cylinder_sides);
    double top = -std::numeric_limits<double>::infinity();
    for (const auto& v : obj.hull.vertices) top = std::max(top, v.z());
    if (!t.Contains(o.position_m.x(), o.position_m.y()) || top <= t.top_z_m) continue;
    for (const auto& face : Faces(o, config.cylinder_sides))
      SampleFace(face, eye, config.point_spacing_m, t.top_z_m, &obj.points_B);
    obj.centroid_B = Eigen::Vector3d::Zero();
    for (const auto& p : obj.points_B) obj.centroid_B += p;
    if (!obj.points_B.empty()) obj.centroid_B /= static_cast<double>(obj.points_B.size());
    // Bounding box on the table: the two body axes nearest the horizontal, projected.
    const Eigen::Matrix3d R = o.orientation.toRotationMatrix();
    int up = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(R(2, a)) > std::abs(R(2, up))) up = a;
    Eigen::Vector3d ax = R.col((up + 1) % 3);
    ax.z() = 0;
    if (ax.norm() < 1e-9) ax = Eigen::Vector3d::UnitX();
    ax.normalize();
    Eigen::Vector3d ay = Eigen::Vector3d::UnitZ().cross(ax);
    double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
    for (const auto& v : obj.hull.vertices) {
      const double q[2] = {ax.dot(v), ay.dot(v)};
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
    }
    if (hi[1] - lo[1] > hi[0] - lo[0]) {
      std::swap(ax, ay);
      ay = -ay;
      std::swap(lo[0], lo[1]);
      std::swap(hi[0], hi[1]);
      const double l1 = -hi[1], h1 = -lo[1];
      lo[1] = l1, hi[1] = h1;
    }
    obj.box.axes_B.col(0) = ax;
    obj.box.axes_B.col(1) = ay;
    obj.box.axes_B.col(2) = Eigen::Vector3d::UnitZ();
    obj.box.extents_m = Eigen::Vector3d(hi[0] - lo[0], hi[1] - lo[1], top - t.top_z_m);
    obj.box.center_B = 0.5 * (lo[0] + hi[0]) * ax + 0.5 * (lo[1] + hi[1]) * ay +
                       Eigen::Vector3d(0, 0, t.top_z_m + 0.5 * (top - t.top_z_m));
    out.objects.push_back(std::move(obj));
  }
  return out;
}

}  // namespace declutter::sim
