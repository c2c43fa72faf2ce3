#include "planning/convex.h"

#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "common/error.h"
#include "perception/polygon_2d.h"

namespace declutter::planning {
namespace {

struct HullFace {
  int v[3];
  Eigen::Vector3d normal;
  double offset;
  bool alive;
};

std::int64_t EdgeKey(int a, int b, int n) { return static_cast<std::int64_t>(a) * n + b; }

bool MakeFace(const std::vector<Eigen::Vector3d>& p, int a, int b, int c, HullFace* f) {
  Eigen::Vector3d n = (p[b] - p[a]).cross(p[c] - p[a]);
  const double len = n.norm();
  if (!(len > 0)) return false;
  n /= len;
  *f = HullFace{{a, b, c}, n, -n.dot(p[a]), true};
  return true;
}

// The initial simplex: the extreme point (least x, then y), the point farthest from it, the point
// farthest from their line, the point farthest from their plane, each farther than `tol`; false when
// the points are degenerate at that tolerance.
bool InitialSimplex(const std::vector<Eigen::Vector3d>& p, double tol, int simplex[4]) {
  const int n = static_cast<int>(p.size());
  int i0 = 0;
  for (int i = 1; i < n; ++i)
    if (p[i].x() < p[i0].x() || (p[i].x() == p[i0].x() && p[i].y() < p[i0].y())) i0 = i;
  int i1 = -1;
  double best = tol;
  for (int i = 0; i < n; ++i) {
    const double d = (p[i] - p[i0]).norm();
    if (d > best) best = d, i1 = i;
  }
  if (i1 < 0) return false;
  const Eigen::Vector3d u = (p[i1] - p[i0]).normalized();
  int i2 = -1;
  best = tol;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d w = p[i] - p[i0];
    const double d = (w - w.dot(u) * u).norm();
    if (d > best) best = d, i2 = i;
  }
  if (i2 < 0) return false;
  const Eigen::Vector3d pn = (p[i1] - p[i0]).cross(p[i2] - p[i0]).normalized();
  int i3 = -1;
  best = tol;
  for (int i = 0; i < n; ++i) {
    const double d = std::abs(pn.dot(p[i] - p[i0]));
    if (d > best) best = d, i3 = i;
  }
  if (i3 < 0) return false;
  simplex[0] = i0, simplex[1] = i1, simplex[2] = i2, simplex[3] = i3;
  return true;
}

// The points other than the simplex's, farthest from the bounding box's centre first (stable), so that
// points on the final hull's faces and edges arrive after the corners that hide them (they would
// otherwise stay as redundant coplanar vertices).
std::vector<int> FarthestFirst(const std::vector<Eigen::Vector3d>& p, const int simplex[4]) {
  const int n = static_cast<int>(p.size());
  const int i0 = simplex[0], i1 = simplex[1], i2 = simplex[2], i3 = simplex[3];
  std::vector<int> order;
  order.reserve(n);
  for (int i = 0; i < n; ++i)
    if (i != i0 && i != i1 && i != i2 && i != i3) order.push_back(i);
  std::vector<double> far(n);
  Eigen::AlignedBox3d bounds;
  for (const auto& q : p) bounds.extend(q);
  for (int i = 0; i < n; ++i) far[i] = (p[i] - bounds.center()).squaredNorm();
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return far[a] > far[b]; });
  return order;
}

// The mesh of the alive faces, with only their vertices (numbered in order of first use).
void CompactHull(const std::vector<Eigen::Vector3d>& p, const std::vector<HullFace>& faces,
                 perception::TriangleMesh* out) {
  const int n = static_cast<int>(p.size());
  std::vector<int> remap(n, -1);
  out->vertices.clear();
  out->triangles.clear();
  for (const auto& f : faces) {
    if (!f.alive) continue;
    Eigen::Vector3i t;
    for (int k = 0; k < 3; ++k) {
      if (remap[f.v[k]] < 0) {
        remap[f.v[k]] = static_cast<int>(out->vertices.size());
        out->vertices.push_back(p[f.v[k]]);
      }
      t[k] = remap[f.v[k]];
    }
    out->triangles.push_back(t);
  }
}

// Outcome of IncrementalHull.
enum class HullOutcome { kOk, kDegenerate, kUnstable };

// The hull of points that span 3-D (checked by the caller); kDegenerate when the initial simplex is
// degenerate at tolerance `tol`; kUnstable when rounding breaks the horizon (the face count runs
// away: seen on swept hulls of noisy segments, 37 million faces from 448 points).
HullOutcome IncrementalHull(const std::vector<Eigen::Vector3d>& p, double tol, perception::TriangleMesh* out) {
  const int n = static_cast<int>(p.size());
  int simplex[4];
  if (!InitialSimplex(p, tol, simplex)) return HullOutcome::kDegenerate;
  const int i0 = simplex[0], i1 = simplex[1], i2 = simplex[2], i3 = simplex[3];

  std::vector<HullFace> faces;
  faces.reserve(4 * n);
  std::unordered_map<std::int64_t, int> edge_face;  // directed edge -> alive face owning it
  const Eigen::Vector3d inside = (p[i0] + p[i1] + p[i2] + p[i3]) / 4.0;
  auto add_face = [&](int a, int b, int c) {
    HullFace f;
    if (!MakeFace(p, a, b, c, &f)) return;
    faces.push_back(f);
    const int id = static_cast<int>(faces.size()) - 1;
    edge_face[EdgeKey(a, b, n)] = id;
    edge_face[EdgeKey(b, c, n)] = id;
    edge_face[EdgeKey(c, a, n)] = id;
  };
  const int tri[4][3] = {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {0, 2, 3}};
  for (const auto& t : tri) {
    int a = simplex[t[0]], b = simplex[t[1]], c = simplex[t[2]];
    const Eigen::Vector3d nn = (p[b] - p[a]).cross(p[c] - p[a]);
    if (nn.dot(inside - p[a]) > 0) std::swap(b, c);
    add_face(a, b, c);
  }

  const std::vector<int> order = FarthestFirst(p, simplex);
  std::vector<int> visible;
  for (int i : order) {
    visible.clear();
    for (int f = 0; f < static_cast<int>(faces.size()); ++f)
      if (faces[f].alive && faces[f].normal.dot(p[i]) + faces[f].offset > tol) visible.push_back(f);
    if (visible.empty()) continue;
    for (int f : visible) faces[f].alive = false;
    // Horizon: edges of visible faces whose twin belongs to a face that stays.
    std::vector<std::pair<int, int>> horizon;
    for (int f : visible) {
      for (int k = 0; k < 3; ++k) {
        const int a = faces[f].v[k], b = faces[f].v[(k + 1) % 3];
        const auto twin = edge_face.find(EdgeKey(b, a, n));
        if (twin != edge_face.end() && faces[twin->second].alive) horizon.emplace_back(a, b);
      }
    }
    for (int f : visible)
      for (int k = 0; k < 3; ++k) {
        const auto it = edge_face.find(EdgeKey(faces[f].v[k], faces[f].v[(k + 1) % 3], n));
        if (it != edge_face.end() && it->second == f) edge_face.erase(it);
      }
    for (const auto& [a, b] : horizon) add_face(a, b, i);
    // A hull of n points has at most 2n - 4 faces; all faces ever made stay far below this.
    if (faces.size() > 64 * static_cast<std::size_t>(n) + 1024) return HullOutcome::kUnstable;
  }

  CompactHull(p, faces, out);
  return out->triangles.size() >= 4 ? HullOutcome::kOk : HullOutcome::kDegenerate;
}

// True if every point lies inside every face plane of the closed mesh, within `tol`.
bool Contains(const perception::TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& points, double tol) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) centre += v;
  centre /= static_cast<double>(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    Eigen::Vector3d n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
    const double len = n.norm();
    if (!(len > 0)) continue;
    n /= len;
    if (n.dot(centre - a) > 0) n = -n;  // outward
    for (const auto& p : points)
      if (n.dot(p - a) > tol) return false;
  }
  return true;
}

}  // namespace

perception::TriangleMesh ConvexHull3d(const std::vector<Eigen::Vector3d>& points, double thicken_m) {
  DECLUTTER_THROW_UNLESS(!points.empty(), "ConvexHull3d: no points");
  Eigen::AlignedBox3d box;
  for (const auto& q : points) {
    DECLUTTER_THROW_UNLESS(q.allFinite(), "ConvexHull3d: non-finite point", q.transpose());
    box.extend(q);
  }
  const double scale = std::max(box.diagonal().norm(), 1e-3);
  const double tol = 1e-10 * scale;
  perception::TriangleMesh mesh;
  // A point within the tolerance of a face's plane is on it. Where rounding still breaks the
  // horizon (normals of slender faces disagree about which side a point is on), the hull is built
  // again with a coarser tolerance, up to 1e-4 of the size (0.1 mm on a 1 m set); a hull that stays
  // unstable becomes the vertical prism of the points (their x-y hull from the lowest to the highest
  // z), which contains them.
  HullOutcome r = HullOutcome::kUnstable;
  for (const double t : {std::max(tol, 1e-3 * thicken_m), 1e-6 * scale, 1e-4 * scale}) {
    r = IncrementalHull(points, t, &mesh);
    if (r == HullOutcome::kOk && !Contains(mesh, points, 10 * t + 1e-9)) r = HullOutcome::kUnstable;
    if (r != HullOutcome::kUnstable) break;
  }
  if (r == HullOutcome::kOk) return mesh;
  if (r == HullOutcome::kUnstable) {
    std::vector<Eigen::Vector2d> xy;
    xy.reserve(points.size());
    for (const auto& q : points) xy.push_back(q.head<2>());
    std::vector<Eigen::Vector3d> prism;
    for (const auto& v : perception::ConvexHull2d(std::move(xy))) {
      prism.emplace_back(v.x(), v.y(), box.min().z());
      prism.emplace_back(v.x(), v.y(), std::max(box.max().z(), box.min().z() + thicken_m));
    }
    if (prism.size() >= 6 && IncrementalHull(prism, 1e-6 * scale, &mesh) == HullOutcome::kOk) return mesh;
  }
  // Degenerate: thicken every point along the three axes (a flat or thin set becomes a thin slab).
  std::vector<Eigen::Vector3d> thick;
  thick.reserve(points.size() * 8);
  for (const auto& q : points)
    for (int k = 0; k < 8; ++k)
      thick.push_back(q + 0.5 * thicken_m * Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1));
  DECLUTTER_DEMAND(IncrementalHull(thick, std::max(tol, 1e-6 * scale), &mesh) == HullOutcome::kOk,
                   "ConvexHull3d: thickened hull failed", points.size());
  return mesh;
}

std::vector<Eigen::Vector2d> ClipConvexPolygons(const std::vector<Eigen::Vector2d>& subject,
                                                const std::vector<Eigen::Vector2d>& clip) {
  std::vector<Eigen::Vector2d> out = subject;
  if (clip.size() < 3) return {};
  for (std::size_t i = 0; i < clip.size() && !out.empty(); ++i) {
    const Eigen::Vector2d a = clip[i], b = clip[(i + 1) % clip.size()];
    auto side = [&](const Eigen::Vector2d& p) { return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x()); };
    std::vector<Eigen::Vector2d> in = std::move(out);
    out.clear();
    for (std::size_t j = 0; j < in.size(); ++j) {
      const Eigen::Vector2d p = in[j], q = in[(j + 1) % in.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
    }
  }
  return out;
}

double ConvexPolygonSignedDistance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    if (!(len > 0)) continue;
    // Outward normal of a counter-clockwise polygon's edge: (e.y, -e.x).
    const double d = ((p - a).x() * e.y() - (p - a).y() * e.x()) / len;
    worst = std::max(worst, d);
  }
  return worst;
}

ConvexSolid MakeConvexSolid(const std::vector<Eigen::Vector3d>& points) {
  const perception::TriangleMesh mesh = ConvexHull3d(points);
  auto verts = std::make_shared<std::vector<fcl::Vector3d>>(mesh.vertices.begin(), mesh.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    faces->push_back(3);
    faces->push_back(t[0]);
    faces->push_back(t[1]);
    faces->push_back(t[2]);
  }
  auto shape = std::make_shared<fcl::Convexd>(verts, static_cast<int>(mesh.triangles.size()), faces);
  shape->computeLocalAABB();
  ConvexSolid s;
  s.shape = shape;
  s.vertices = mesh.vertices;
  for (const auto& v : mesh.vertices) s.local_box.extend(v);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d n =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    if (!(n.norm() > 1e-15)) continue;
    const Eigen::Vector3d u = n.normalized();
    bool seen = false;
    for (const auto& m : s.face_normals) seen = seen || m.dot(u) > 1 - 1e-9;
    if (!seen) s.face_normals.push_back(u);
  }
  return s;
}

ConvexSolid MakeBoxSolid(const Eigen::AlignedBox3d& box) {
  // Explicit corners and 12 outward triangles (no hull needed): corner k has x from bit 0, y from
  // bit 1, z from bit 2.
  DECLUTTER_THROW_UNLESS(!box.isEmpty() && (box.sizes().array() > 0).all(), "MakeBoxSolid: box must have volume",
                         box.sizes().transpose());
  auto verts = std::make_shared<std::vector<fcl::Vector3d>>();
  for (int k = 0; k < 8; ++k)
    verts->emplace_back(k & 1 ? box.max().x() : box.min().x(), k & 2 ? box.max().y() : box.min().y(),
                        k & 4 ? box.max().z() : box.min().z());
  static const int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& q : kQuads) faces->insert(faces->end(), {4, q[0], q[1], q[2], q[3]});
  auto shape = std::make_shared<fcl::Convexd>(verts, 6, faces);
  shape->computeLocalAABB();
  ConvexSolid s;
  s.shape = shape;
  s.vertices.assign(verts->begin(), verts->end());
  s.local_box = box;
  s.face_normals = {-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(),
                    Eigen::Vector3d::UnitY(),  -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()};
  return s;
}

Eigen::AlignedBox3d PlacedSolid::BoxInBase() const {
  Eigen::AlignedBox3d b;
  if (X_BS.linear().isIdentity(0.0)) {
    b = solid->local_box;
    b.translate(X_BS.translation());
    return b;
  }
  for (const auto& v : solid->vertices) b.extend(X_BS * v);
  return b;
}

double FaceAxisPenetration(const PlacedSolid& a, const PlacedSolid& b) {
  double pen = std::numeric_limits<double>::infinity();
  for (const PlacedSolid* owner : {&a, &b}) {
    for (const auto& n_S : owner->solid->face_normals) {
      const Eigen::Vector3d n = owner->X_BS.linear() * n_S;
      double amin = std::numeric_limits<double>::infinity(), amax = -amin, bmin = amin, bmax = -amin;
      for (const auto& v : a.solid->vertices) {
        const double x = n.dot(a.X_BS * v);
        amin = std::min(amin, x), amax = std::max(amax, x);
      }
      for (const auto& v : b.solid->vertices) {
        const double x = n.dot(b.X_BS * v);
        bmin = std::min(bmin, x), bmax = std::max(bmax, x);
      }
      const double overlap = std::min(amax - bmin, bmax - amin);
      if (overlap <= 0) return 0.0;
      pen = std::min(pen, overlap);
    }
  }
  return std::isfinite(pen) ? pen : 0.0;
}

double SignedDistance(const PlacedSolid& a, const PlacedSolid& b, double cutoff_m, QueryStats* stats) {
  const double box_gap = a.BoxInBase().exteriorDistance(b.BoxInBase());
  if (box_gap > cutoff_m) {
    if (stats) ++stats->box_rejects;
    return box_gap;
  }
  if (stats) ++stats->fcl_queries;
  // GJK distance only: FCL's EPA (signed distance) asserts on overlaps with coplanar faces (a box
  // standing on a box), so penetration depths come from the face-axis test.
  fcl::DistanceRequestd request(false, false, 1e-6, 1e-6, 1e-7, fcl::GST_LIBCCD);
  fcl::DistanceResultd result;
  const fcl::Transform3d ta(a.X_BS.matrix()), tb(b.X_BS.matrix());
  fcl::distance(a.solid->shape.get(), ta, b.solid->shape.get(), tb, request, result);
  const double d = result.min_distance;
  if (d > 1e-9) return d;
  return -FaceAxisPenetration(a, b);
}

}  // namespace declutter::planning
