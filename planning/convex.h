#pragma once
/// @file
/// Convex geometry for the predicates: 3-D and 2-D convex hulls, convex polygon clipping, and FCL
/// convex-convex signed distance with an axis-aligned-box early exit and a query counter.
/// Every FCL shape is built once (per frame, per object or per sweep) and reused through transforms
/// (docs/facts/thesis-implementation.md bug B12).

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <vector>

#include "perception/tabletop_scene.h"

namespace fcl {
template <typename S>
class Convex;
}  // namespace fcl

namespace declutter::planning {

/// 3-D convex hull of `points` (incremental algorithm), as a closed triangle mesh with
/// counter-clockwise (outward) triangles and only the hull's vertices. Flat or degenerate inputs
/// (all points coplanar, collinear or coincident) are thickened by `thicken_m` along the missing
/// directions so that the result is always a valid solid. The result is checked to contain every
/// point; where rounding breaks the incremental construction it is rebuilt with a coarser tolerance
/// (at most 1e-4 of the set's size), and failing that it is the points' vertical prism (x-y hull from
/// the lowest to the highest z), which contains them. Throws BadInput on an empty input or a
/// non-finite point.
perception::TriangleMesh ConvexHull3d(const std::vector<Eigen::Vector3d>& points, double thicken_m = 1e-4);

// 2-D hulls and areas: perception/polygon_2d.h (ConvexHull2d, PolygonArea).
/// Intersection of two convex counter-clockwise polygons (Sutherland-Hodgman); empty if disjoint.
std::vector<Eigen::Vector2d> ClipConvexPolygons(const std::vector<Eigen::Vector2d>& subject,
                                                const std::vector<Eigen::Vector2d>& clip);
/// Signed distance from p to the border of a convex counter-clockwise polygon: negative inside
/// (minus the distance to the nearest edge line), positive outside (an upper bound of the
/// Euclidean distance is not needed: the value is the largest edge-line violation).
double ConvexPolygonSignedDistance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon);

/// An FCL convex solid built once: its shape in its own frame and its vertices (for bounding boxes).
struct ConvexSolid {
  std::shared_ptr<const fcl::Convex<double>> shape;  ///< FCL shape, vertices in the solid's frame
  std::vector<Eigen::Vector3d> vertices;             ///< the same vertices
  Eigen::AlignedBox3d local_box;                     ///< bounding box in the solid's frame
  std::vector<Eigen::Vector3d> face_normals;         ///< distinct outward face normals, in the solid's frame
};

/// Builds the FCL solid of the convex hull of `points` (the points are hulled first, so any point
/// set is accepted).
ConvexSolid MakeConvexSolid(const std::vector<Eigen::Vector3d>& points);
/// Builds the FCL solid of an axis-aligned box given in the solid's frame.
ConvexSolid MakeBoxSolid(const Eigen::AlignedBox3d& box);

/// A solid placed in the base frame B: X_BS maps the solid's frame to B.
struct PlacedSolid {
  const ConvexSolid* solid = nullptr;
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();
  /// Bounding box in B (of the transformed vertices).
  Eigen::AlignedBox3d BoxInBase() const;
};

/// Counts of narrow-phase queries, for the benchmark.
struct QueryStats {
  std::int64_t fcl_queries = 0;    ///< FCL signed-distance calls made
  std::int64_t box_rejects = 0;    ///< queries answered by the bounding boxes alone
  std::int64_t hulls_built = 0;    ///< convex hulls built (objects and sweeps)
};

/// Penetration depth of two placed solids by the separating-axis test over both solids' face
/// normals [m]: 0 if one of them separates the solids, else the smallest overlap along them. Exact
/// for vertical prisms (the rich hulls, boxes, upright cylinders) and an upper bound otherwise.
double FaceAxisPenetration(const PlacedSolid& a, const PlacedSolid& b);

/// Signed distance between two placed solids [m]: the Euclidean distance when apart (FCL + libccd
/// GJK), minus the penetration depth when they touch or overlap (FaceAxisPenetration: FCL's EPA
/// asserts, and aborts the process, on overlaps with coplanar faces such as a box standing on a box,
/// and reports a depth of 0 for a box inside a longer box of the same cross-section). When the
/// bounding boxes are more than `cutoff_m` apart the box distance (a lower bound, >= cutoff_m) is
/// returned without an FCL call.
double SignedDistance(const PlacedSolid& a, const PlacedSolid& b, double cutoff_m, QueryStats* stats);

}  // namespace declutter::planning
