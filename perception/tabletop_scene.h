#pragma once
/// @file
/// `TabletopScene`: perception's output and the planning stage's input (docs/architecture.md). Plain data in the
/// robot base frame B; no PCL types, so planning needs no PCL.

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "common/ids.h"

namespace declutter::perception {

/// The table's supporting plane: points p with normal_B · p + offset_m = 0; normal_B is unit length
/// and points up, away from the table (toward the camera), whatever sign RANSAC returned.
struct TablePlane {
  Eigen::Vector3d normal_B = Eigen::Vector3d::UnitZ();  ///< unit normal, pointing up
  double offset_m = 0.0;                                 ///< plane offset d in n·p + d = 0
  /// Signed height of p above the plane [m] (positive above the table).
  double Height(const Eigen::Vector3d& p_B) const { return normal_B.dot(p_B) + offset_m; }
  /// Orthogonal projection of p onto the plane.
  Eigen::Vector3d Project(const Eigen::Vector3d& p_B) const { return p_B - Height(p_B) * normal_B; }
};

/// A closed triangle mesh (a convex hull), vertices in B.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices, counter-clockwise seen from outside
};

/// A box on the table plane: centre, axes and extents. Axis 0 and 1 lie in the table plane
/// (axis 0 the longer horizontal extent), axis 2 is the table normal.
struct OrientedBox {
  Eigen::Vector3d center_B = Eigen::Vector3d::Zero();       ///< box centre
  Eigen::Matrix3d axes_B = Eigen::Matrix3d::Identity();     ///< columns: unit axes 0, 1, 2
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();      ///< full side lengths along the axes
};

/// One object on the table as seen by perception (or built from ground truth).
struct TabletopObject {
  ObjectId id;                              ///< stable id (scene id in ground truth, tracked id otherwise)
  std::vector<Eigen::Vector3d> points_B;    ///< the object's measured points
  TriangleMesh hull;                        ///< "rich" convex hull: points plus their table projections (thesis §4.2.1)
  Eigen::Vector3d centroid_B = Eigen::Vector3d::Zero();  ///< centroid of points_B
  OrientedBox box;                          ///< oriented bounding box on the table plane
};

/// The tabletop: the table and the objects on it.
struct TabletopScene {
  TablePlane table;
  std::vector<Eigen::Vector3d> table_hull_B;  ///< table top outline: convex polygon on the plane, in order
  std::vector<TabletopObject> objects;
};

}  // namespace declutter::perception
