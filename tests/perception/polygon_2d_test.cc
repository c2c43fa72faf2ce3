// MinimumAreaRectangle (perception/polygon_2d.h): the box stage of MakeTabletopObject, alone.

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <cmath>

#include "perception/polygon_2d.h"

using namespace declutter::perception;

TEST_CASE("minimum-area rectangle of a turned rectangle lies along its sides", "[perception][polygon]") {
  const double yaw = 0.4, w = 0.10, h = 0.04;
  const Eigen::Rotation2Dd R(yaw);
  const Eigen::Vector2d c(0.5, -0.2);
  std::vector<Eigen::Vector2d> corners;
  for (const auto& q : {Eigen::Vector2d(-w / 2, -h / 2), Eigen::Vector2d(w / 2, -h / 2), Eigen::Vector2d(w / 2, h / 2),
                        Eigen::Vector2d(-w / 2, h / 2)})
    corners.push_back(c + R * q);
  const Rectangle2d r = MinimumAreaRectangle(ConvexHull2d(corners));
  const Eigen::Vector2d size = r.hi - r.lo;
  CHECK(size.prod() == Approx(w * h).epsilon(1e-9));
  CHECK(std::max(size.x(), size.y()) == Approx(w).epsilon(1e-9));
  // The first side is along one of the rectangle's sides: parallel or perpendicular to yaw.
  const Eigen::Vector2d side = R * Eigen::Vector2d::UnitX();
  CHECK(std::abs(r.direction.dot(side) * (side.x() * r.direction.y() - side.y() * r.direction.x())) < 1e-9);
  CHECK(r.direction.norm() == Approx(1.0));
  // Its centre, back in the plane, is the rectangle's.
  const Eigen::Vector2d b(-r.direction.y(), r.direction.x());
  const Eigen::Vector2d mid = 0.5 * (r.lo + r.hi);
  CHECK((mid.x() * r.direction + mid.y() * b - c).norm() < 1e-9);
}

TEST_CASE("minimum-area rectangle of an obtuse triangle stands on its longest side", "[perception][polygon]") {
  // Flush on (0,0)-(10,0): 10 x 1; on the other two sides 900/82 and 50.
  const Rectangle2d r = MinimumAreaRectangle({{0, 0}, {10, 0}, {1, 1}});
  CHECK(r.direction.isApprox(Eigen::Vector2d(1, 0)));
  CHECK((r.hi - r.lo).isApprox(Eigen::Vector2d(10, 1)));
  CHECK(r.lo.isApprox(Eigen::Vector2d(0, 0)));
}

TEST_CASE("minimum-area rectangle of a polygon without an edge is the default", "[perception][polygon]") {
  const Rectangle2d none = MinimumAreaRectangle({});
  CHECK(none.direction == Eigen::Vector2d(1, 0));
  CHECK(none.hi == none.lo);
  const Rectangle2d point = MinimumAreaRectangle({{0.3, 0.3}, {0.3, 0.3}});
  CHECK(point.direction == Eigen::Vector2d(1, 0));
}
