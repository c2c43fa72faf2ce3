#pragma once
/// @file
/// Small 2-D polygon helpers shared by the tabletop pipeline (convex hulls of footprints on the table).

#include <Eigen/Core>

#include <vector>

namespace declutter::perception {

/// Convex hull of 2-D points (Andrew's monotone chain): counter-clockwise, no repeated or collinear
/// vertices. Fewer than 3 distinct points come back as they are (deduplicated, sorted).
std::vector<Eigen::Vector2d> ConvexHull2d(std::vector<Eigen::Vector2d> points);

/// Area of a simple polygon (positive if counter-clockwise).
double PolygonArea(const std::vector<Eigen::Vector2d>& polygon);

/// Distance from `p` to the boundary of `polygon` (its closed edge chain), inside or outside.
/// Infinity for an empty polygon.
double DistanceToBoundary(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// The point of the boundary of `polygon` (its closed edge chain) nearest to `p`. Throws BadInput for
/// an empty polygon.
Eigen::Vector2d ClosestBoundaryPoint(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// True if `p` lies inside or on the counter-clockwise convex polygon `polygon` (at least 3 vertices).
bool InsideConvexPolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// A rectangle in the plane as MinimumAreaRectangle gives it: the unit direction of its first side,
/// and its extremes along (direction, left normal of direction).
struct Rectangle2d {
  Eigen::Vector2d direction{1, 0};
  Eigen::Vector2d lo{0, 0}, hi{0, 0};
};

/// The minimum-area rectangle around a convex polygon (rotating calipers: one side on an edge of the
/// polygon). Edges shorter than 1e-12 are skipped; of areas equal within 1e-15 the first edge's wins.
/// A polygon without such an edge gives the default Rectangle2d.
Rectangle2d MinimumAreaRectangle(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace declutter::perception
