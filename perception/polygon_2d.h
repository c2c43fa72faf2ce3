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

}  // namespace declutter::perception
