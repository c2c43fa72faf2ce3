#include "sim/scene_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <utility>

#include "common/error.h"

namespace declutter::sim {
namespace {

/// Signed distance of two oriented boxes (centre, rotation, half extents) by the separating-axis
/// theorem over the 15 candidate axes: the exact penetration depth when they overlap (negative), a
/// lower bound of the gap otherwise (exact for face-to-face gaps).
double ObbDistance(const Eigen::Vector3d& c1, const Eigen::Matrix3d& R1, const Eigen::Vector3d& h1,
                   const Eigen::Vector3d& c2, const Eigen::Matrix3d& R2, const Eigen::Vector3d& h2) {
  double best = -std::numeric_limits<double>::infinity();
  auto test = [&](Eigen::Vector3d axis) {
    const double n = axis.norm();
    if (n < 1e-9) return;
    axis /= n;
    const double r1 = (R1.transpose() * axis).cwiseAbs().dot(h1);
    const double r2 = (R2.transpose() * axis).cwiseAbs().dot(h2);
    best = std::max(best, std::abs((c2 - c1).dot(axis)) - r1 - r2);
  };
  for (int i = 0; i < 3; ++i) {
    test(R1.col(i));
    test(R2.col(i));
    for (int j = 0; j < 3; ++j) test(R1.col(i).cross(R2.col(j)));
  }
  return best;
}

/// MuJoCo 2.2.2's box-box collider reports only half the penetration depth of face contacts, so box
/// pairs use the exact SAT distance instead.
double BoxBoxDistance(const mjData* d, const mjModel* m, int g1, int g2) {
  return ObbDistance(Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g1),
                     Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g1),
                     Eigen::Map<const Eigen::Vector3d>(m->geom_size + 3 * g1),
                     Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g2),
                     Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g2),
                     Eigen::Map<const Eigen::Vector3d>(m->geom_size + 3 * g2));
}

Eigen::Vector3d ObbHalfExtents(const SceneObject& o) {
  if (o.shape == ShapeType::kBox) return 0.5 * o.size_m;
  return Eigen::Vector3d(o.radius_m, o.radius_m, 0.5 * o.height_m);
}

}  // namespace

std::vector<ObjectContact> ObjectContacts(const SimWorld& world, double margin_m) {
  DECLUTTER_THROW_UNLESS(margin_m >= 0.0, margin_m);
  // A private copy of the model with the margin on every object geom and room for many contacts.
  ModelPtr m(mj_copyModel(nullptr, world.model()));
  std::map<int, int> geom_to_index;
  for (int k = 0; k < world.num_objects(); ++k) {
    geom_to_index[world.object_geom_id(k)] = k;
    m->geom_margin[world.object_geom_id(k)] = margin_m;
  }
  m->nconmax = std::max(m->nconmax, 200 * std::max(1, world.num_objects()));
  DataPtr d(mj_makeData(m.get()));
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = world.data()->qpos[i];
  mj_fwdPosition(m.get(), d.get());

  std::map<std::pair<int, int>, ObjectContact> best;  // (index_a, other geom or -1-index_b) -> contact
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const auto g1 = geom_to_index.find(con.geom1), g2 = geom_to_index.find(con.geom2);
    if (g1 == geom_to_index.end() && g2 == geom_to_index.end()) continue;
    ObjectContact oc;
    oc.distance_m = con.dist;
    if (m->geom_type[con.geom1] == mjGEOM_BOX && m->geom_type[con.geom2] == mjGEOM_BOX) {
      oc.distance_m = BoxBoxDistance(d.get(), m.get(), con.geom1, con.geom2);
    }
    const Eigen::Vector3d n12(con.frame[0], con.frame[1], con.frame[2]);  // from geom1 to geom2
    int other_geom;
    if (g1 != geom_to_index.end() && g2 != geom_to_index.end()) {
      // Two objects: a is the lower index.
      const bool first_is_a = g1->second < g2->second;
      oc.index_a = first_is_a ? g1->second : g2->second;
      oc.index_b = first_is_a ? g2->second : g1->second;
      other_geom = first_is_a ? con.geom2 : con.geom1;
      oc.normal_B = first_is_a ? Eigen::Vector3d(-n12) : n12;
    } else if (g1 != geom_to_index.end()) {
      oc.index_a = g1->second;
      other_geom = con.geom2;
      oc.normal_B = -n12;
    } else {
      oc.index_a = g2->second;
      other_geom = con.geom1;
      oc.normal_B = n12;
    }
    const char* name = mj_id2name(m.get(), mjOBJ_GEOM, other_geom);
    oc.other = name ? name : ("geom " + std::to_string(other_geom));
    const auto key = std::make_pair(oc.index_a, other_geom);
    const auto it = best.find(key);
    if (it == best.end() || oc.distance_m < it->second.distance_m) best[key] = oc;
  }
  std::vector<ObjectContact> out;
  for (auto& [key, oc] : best) out.push_back(oc);
  return out;
}

std::vector<ObjectContact> FindInterpenetrations(const SimWorld& world, double tolerance_m) {
  std::vector<ObjectContact> out;
  for (const ObjectContact& c : ObjectContacts(world, 0.0)) {
    if (c.distance_m < -tolerance_m) out.push_back(c);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ObjectContact& a, const ObjectContact& b) { return a.distance_m < b.distance_m; });
  return out;
}

std::vector<Support> FindSupports(const SimWorld& world, double contact_margin_m) {
  std::vector<Support> out(world.num_objects());
  const double cos60 = 0.5;
  for (const ObjectContact& c : ObjectContacts(world, contact_margin_m)) {
    if (c.distance_m > contact_margin_m) continue;
    if (c.index_b >= 0) {
      if (c.normal_B.z() > cos60) out[c.index_a].on_objects.push_back(c.index_b);
      if (c.normal_B.z() < -cos60) out[c.index_b].on_objects.push_back(c.index_a);
    } else if (c.other == "table_top") {
      if (c.normal_B.z() > cos60) out[c.index_a].on_table = true;
    } else if (c.other.rfind("bin_", 0) == 0) {
      out[c.index_a].in_bin = true;
    }
  }
  for (Support& s : out) {
    std::sort(s.on_objects.begin(), s.on_objects.end());
    s.on_objects.erase(std::unique(s.on_objects.begin(), s.on_objects.end()), s.on_objects.end());
  }
  return out;
}

std::vector<Neighbour> NearestNeighbours(const SimWorld& world, double range_m) {
  std::vector<Neighbour> out(world.num_objects());
  for (const ObjectContact& c : ObjectContacts(world, range_m)) {
    if (c.index_b < 0 || c.distance_m > range_m) continue;
    for (const auto& [self, other] : {std::make_pair(c.index_a, c.index_b), std::make_pair(c.index_b, c.index_a)}) {
      if (c.distance_m < out[self].gap_m) out[self] = Neighbour{other, c.distance_m};
    }
  }
  return out;
}

Eigen::Vector3d AabbHalfExtents(const SceneObject& o) {
  const Eigen::Matrix3d R = o.orientation.normalized().toRotationMatrix();
  if (o.shape == ShapeType::kBox) return R.cwiseAbs() * (0.5 * o.size_m);
  // Cylinder with axis a = R z: extent along world axis e is |a.e| h/2 + r sqrt(1 - (a.e)^2).
  const Eigen::Vector3d a = R.col(2);
  Eigen::Vector3d h;
  for (int i = 0; i < 3; ++i) {
    h[i] = std::abs(a[i]) * 0.5 * o.height_m + o.radius_m * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
  }
  return h;
}

double BoundingBoxGap(const SceneObject& a, const SceneObject& b) {
  return ObbDistance(a.position_m, a.orientation.normalized().toRotationMatrix(), ObbHalfExtents(a), b.position_m,
                     b.orientation.normalized().toRotationMatrix(), ObbHalfExtents(b));
}

double LowestPointZ(const SceneObject& o) { return o.position_m.z() - AabbHalfExtents(o).z(); }

double NarrowHorizontalSideM(const SceneObject& o) {
  const Eigen::Matrix3d R = o.orientation.normalized().toRotationMatrix();
  if (o.shape == ShapeType::kCylinder) {
    // Width along a horizontal unit d: 2 r sqrt(1 - (d.a)^2) + h |d.a|, a the axis; concave in d.a,
    // so the minimum is at d across the axis's shadow (2 r) or along it.
    const double t = R.col(2).head<2>().norm();
    return std::min(2.0 * o.radius_m, 2.0 * o.radius_m * std::sqrt(std::max(0.0, 1.0 - t * t)) + o.height_m * t);
  }
  // A box's shadow is a centrally symmetric polygon whose edges are the shadows of its axes; its
  // minimum width is across one of them. Width along d: sum_k |d.R_k| size_k.
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d e = R.col(k).head<2>();
    if (e.norm() < 1e-9) continue;
    const Eigen::Vector2d d = Eigen::Vector2d(-e.y(), e.x()).normalized();
    double w = 0;
    for (int i = 0; i < 3; ++i) w += std::abs(d.dot(R.col(i).head<2>())) * o.size_m[i];
    best = std::min(best, w);
  }
  return best;
}

bool IsRemovable(const SceneObject& object, const GripperDimensions& gripper) {
  return NarrowHorizontalSideM(object) <= gripper.opening_width_m - gripper.grasp_fit_clearance_m + 1e-9;
}

}  // namespace declutter::sim
