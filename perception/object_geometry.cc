// MakeTabletopObject (declared in perception/tabletop.h): centroid, rich convex hull, box on the table.

#include <pcl/Vertices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/surface/convex_hull.h>
// Instantiated here from PCL's own implementation rather than taken from libpcl_surface, which
// pulls in VTK at start-up (issue 16); the hull itself is qhull's.
#include <pcl/surface/impl/convex_hull.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "perception/polygon_2d.h"
#include "perception/tabletop.h"

namespace declutter::perception {

namespace {

// The "rich" convex hull (thesis §4.2.1): qhull's 3-D hull (through PCL) of the points together with
// their projections onto the table, its triangles turned counter-clockwise seen from outside. Throws
// DegenerateSegment for a hull without volume.
TriangleMesh RichConvexHull(const std::vector<Eigen::Vector3d>& points_B, const TablePlane& table, ObjectId id) {
  TriangleMesh mesh;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(2 * points_B.size());
  for (const auto& p : points_B) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
    const Eigen::Vector3d q = table.Project(p);
    cloud->push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())));
  }
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setDimension(3);
  hull.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZ> vertices;
  std::vector<pcl::Vertices> polygons;
  hull.reconstruct(vertices, polygons);
  if (vertices.size() < 4 || polygons.empty())
    throw DegenerateSegment("segment " + std::to_string(id.value()) + ": degenerate hull of its " +
                            std::to_string(points_B.size()) + " points");
  Eigen::Vector3d inside = Eigen::Vector3d::Zero();
  for (const auto& v : vertices) {
    mesh.vertices.emplace_back(v.x, v.y, v.z);
    inside += mesh.vertices.back();
  }
  inside /= static_cast<double>(vertices.size());  // strictly inside a non-degenerate convex hull
  for (const auto& poly : polygons) {
    DECLUTTER_DEMAND(poly.vertices.size() == 3, poly.vertices.size());
    Eigen::Vector3i t(static_cast<int>(poly.vertices[0]), static_cast<int>(poly.vertices[1]),
                      static_cast<int>(poly.vertices[2]));
    const Eigen::Vector3d& p0 = mesh.vertices[t[0]];
    const Eigen::Vector3d normal = (mesh.vertices[t[1]] - p0).cross(mesh.vertices[t[2]] - p0);
    if (normal.dot(p0 - inside) < 0) std::swap(t[1], t[2]);
    mesh.triangles.push_back(t);
  }
  return mesh;
}

}  // namespace

TabletopObject MakeTabletopObject(ObjectId id, std::vector<Eigen::Vector3d> points_B, const TablePlane& table) {
  if (points_B.size() < 3)
    throw DegenerateSegment("segment " + std::to_string(id.value()) + " has " + std::to_string(points_B.size()) +
                            " points (an object needs 3)");
  TabletopObject object;
  object.id = id;
  const Eigen::Vector3d n = table.normal_B;

  // Centroid.
  for (const auto& p : points_B) object.centroid_B += p;
  object.centroid_B /= static_cast<double>(points_B.size());

  // In-plane basis (e1 from B's x axis where possible, so that boxes are reproducible).
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - n.x() * n;
  if (e1.norm() < 0.1) e1 = Eigen::Vector3d::UnitY() - n.y() * n;
  e1.normalize();
  const Eigen::Vector3d e2 = n.cross(e1);
  const Eigen::Vector3d origin = -table.offset_m * n;

  // Box: minimum-area rectangle of the projected points (rotating calipers over the 2-D hull's edges).
  std::vector<Eigen::Vector2d> flat;
  flat.reserve(points_B.size());
  std::vector<double> heights;
  heights.reserve(points_B.size());
  for (const auto& p : points_B) {
    flat.emplace_back(e1.dot(p - origin), e2.dot(p - origin));
    heights.push_back(table.Height(p));
  }
  // The box top: the 98th percentile of the heights, robust to the sensor's outliers (the hull keeps all).
  const std::size_t top_index = std::min(heights.size() - 1, static_cast<std::size_t>(0.98 * heights.size()));
  std::nth_element(heights.begin(), heights.begin() + top_index, heights.end());
  const double top_m = std::max(0.0, heights[top_index]);
  const std::vector<Eigen::Vector2d> hull2 = ConvexHull2d(flat);
  if (hull2.size() < 3)
    throw DegenerateSegment("segment " + std::to_string(id.value()) + ": its " + std::to_string(points_B.size()) +
                            " points project onto a line on the table");
  const Rectangle2d rect = MinimumAreaRectangle(hull2);
  const Eigen::Vector2d best_dir = rect.direction, best_lo = rect.lo, best_hi = rect.hi;
  Eigen::Vector2d a = best_dir, b(-a.y(), a.x());
  Eigen::Vector2d size = best_hi - best_lo;
  const Eigen::Vector2d mid_ab = 0.5 * (best_lo + best_hi);
  const Eigen::Vector2d mid = mid_ab.x() * a + mid_ab.y() * b;
  if (size.y() > size.x()) {
    a = Eigen::Vector2d(b);
    size = Eigen::Vector2d(size.y(), size.x());
  }
  if (a.x() < -1e-12 || (std::abs(a.x()) <= 1e-12 && a.y() < 0)) a = -a;  // canonical sign
  const Eigen::Vector3d axis0 = (a.x() * e1 + a.y() * e2).normalized();
  object.box.axes_B.col(0) = axis0;
  object.box.axes_B.col(1) = n.cross(axis0);
  object.box.axes_B.col(2) = n;
  object.box.extents_m = Eigen::Vector3d(size.x(), size.y(), top_m);
  object.box.center_B = origin + mid.x() * e1 + mid.y() * e2 + 0.5 * top_m * n;

  // Rich convex hull: the points together with their projections onto the table (thesis §4.2.1).
  object.hull = RichConvexHull(points_B, table, id);
  object.points_B = std::move(points_B);
  return object;
}

}  // namespace declutter::perception
