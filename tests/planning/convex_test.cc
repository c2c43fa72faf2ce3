#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/paths.h"
#include "common/rng.h"
#include "perception/polygon_2d.h"
#include "planning/convex.h"
#include "planning/gripper_model.h"

using namespace declutter;
using namespace declutter::planning;

namespace {

ConvexSolid Cube(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) { return MakeBoxSolid(Eigen::AlignedBox3d(lo, hi)); }

PlacedSolid At(const ConvexSolid& s, const Eigen::Vector3d& t = Eigen::Vector3d::Zero()) {
  PlacedSolid p;
  p.solid = &s;
  p.X_BS.translation() = t;
  return p;
}

}  // namespace

TEST_CASE("ConvexHull3d keeps only the corners of a box filled with points", "[planning][convex]") {
  Rng rng(7);
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 8; ++k) pts.emplace_back(k & 1 ? 0.1 : 0.0, k & 2 ? 0.2 : 0.0, k & 4 ? 0.05 : 0.0);
  for (int i = 0; i < 300; ++i) pts.emplace_back(rng.Uniform(0, 0.1), rng.Uniform(0, 0.2), rng.Uniform(0, 0.05));
  // Points on the faces (coplanar with the hull) must not survive either.
  for (int i = 0; i < 50; ++i) pts.emplace_back(rng.Uniform(0, 0.1), rng.Uniform(0, 0.2), 0.05);
  const auto mesh = ConvexHull3d(pts);
  CHECK(mesh.vertices.size() == 8);
  CHECK(mesh.triangles.size() == 12);
  // Outward orientation: every triangle's normal points away from the centre.
  const Eigen::Vector3d c(0.05, 0.1, 0.025);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    CHECK(n.dot(mesh.vertices[t[0]] - c) > 0);
  }
}

TEST_CASE("ConvexHull3d thickens a flat point set into a thin solid", "[planning][convex]") {
  std::vector<Eigen::Vector3d> pts = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0.1, 0.1, 0}};
  const auto mesh = ConvexHull3d(pts, 1e-4);
  CHECK(mesh.vertices.size() >= 8);
  CHECK(mesh.vertices.size() <= 12);  // redundant points on the thin slab's edges may stay
  // Closed: every directed edge has its reverse.
  std::set<std::pair<int, int>> edges;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) edges.insert({t[k], t[(k + 1) % 3]});
  for (const auto& [a, b] : edges) CHECK(edges.count({b, a}) == 1);
  double zmin = 1, zmax = -1;
  for (const auto& v : mesh.vertices) zmin = std::min(zmin, v.z()), zmax = std::max(zmax, v.z());
  CHECK(zmax - zmin == Approx(1e-4).margin(1e-9));
  CHECK_THROWS_AS(ConvexHull3d({}), BadInput);
}

TEST_CASE("SignedDistance of FCL convex solids matches the analytic box distance", "[planning][convex]") {
  const ConvexSolid a = Cube({0, 0, 0}, {0.1, 0.1, 0.1});
  const ConvexSolid b = Cube({0, 0.02, 0.02}, {0.05, 0.08, 0.08});
  QueryStats stats;
  for (double gap : {0.05, 0.02, 0.001, -0.001, -0.02}) {
    const double d = SignedDistance(At(a), At(b, {0.1 + gap, 0, 0}), 1.0, &stats);
    CHECK(d == Approx(gap).margin(1e-5));
  }
  CHECK(stats.fcl_queries == 5);
  // Far apart: answered by the bounding boxes, a lower bound beyond the cutoff.
  const double far = SignedDistance(At(a), At(b, {0.5, 0, 0}), 0.05, &stats);
  CHECK(far == Approx(0.4).margin(1e-9));
  CHECK(stats.box_rejects == 1);
  // A solid deep inside another is a collision (full containment, bug B2's second half).
  const ConvexSolid small = Cube({0.04, 0.04, 0.04}, {0.06, 0.06, 0.06});
  CHECK(SignedDistance(At(a), At(small), 1.0, &stats) < -0.03);
}

TEST_CASE("2-D hull, area and convex clipping", "[planning][convex]") {
  const std::vector<Eigen::Vector2d> sq = perception::ConvexHull2d({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, 0}});
  REQUIRE(sq.size() == 4);
  CHECK(perception::PolygonArea(sq) == Approx(1.0));
  const std::vector<Eigen::Vector2d> moved = perception::ConvexHull2d({{0.5, 0.25}, {1.5, 0.25}, {1.5, 1.25}, {0.5, 1.25}});
  CHECK(perception::PolygonArea(ClipConvexPolygons(sq, moved)) == Approx(0.5 * 0.75));
  const std::vector<Eigen::Vector2d> apart = perception::ConvexHull2d({{2, 2}, {3, 2}, {3, 3}});
  CHECK(ClipConvexPolygons(sq, apart).size() < 3);
  CHECK(ConvexPolygonSignedDistance({0.5, 0.5}, sq) == Approx(-0.5));
  CHECK(ConvexPolygonSignedDistance({1.25, 0.5}, sq) == Approx(0.25));
}

TEST_CASE("GripperModel boxes follow models/gripper.json", "[planning][gripper]") {
  const GripperDimensions d = DefaultGripperDimensions();
  const GripperModel g(d);
  REQUIRE(g.open().size() == 4);
  REQUIRE(g.closed().size() == 4);
  // Open: inner faces opening apart, outer width opening + 2 fingers; palm above the fingers.
  CHECK(g.open()[0].box_G.min().x() - g.open()[1].box_G.max().x() == Approx(d.opening_width_m));
  CHECK(g.open()[0].box_G.max().x() - g.open()[1].box_G.min().x() == Approx(d.open_outer_width_m()));
  CHECK(g.closed()[0].box_G.min().x() - g.closed()[1].box_G.max().x() == Approx(d.closed_width_m));
  CHECK(g.closed()[0].box_G.max().x() - g.closed()[1].box_G.min().x() == Approx(d.closed_outer_width_m()));
  CHECK(g.open()[2].box_G.sizes().x() == Approx(d.open_outer_width_m()));
  CHECK(g.closed()[2].box_G.sizes().x() == Approx(d.open_outer_width_m()));  // one rigid palm
  for (const auto* parts : {&g.open(), &g.closed()}) {
    CHECK((*parts)[0].box_G.max().z() == Approx(0.0));  // fingertips at the TCP plane
    CHECK((*parts)[0].box_G.min().z() == Approx(-d.finger_length_m));
    CHECK((*parts)[2].box_G.min().z() == Approx(-d.tcp_from_mount_m));
    // The wrist: a column on the tool axis, from the tool plate up.
    CHECK((*parts)[3].name == "wrist");
    CHECK((*parts)[3].box_G.max().z() == Approx(-d.tcp_from_mount_m));
    CHECK((*parts)[3].box_G.min().z() == Approx(-d.tcp_from_mount_m - d.wrist_envelope_height_m));
    CHECK((*parts)[3].box_G.sizes().x() == Approx(d.wrist_envelope_width_m));
    CHECK((*parts)[3].box_G.center().head<2>().norm() < 1e-12);
    CHECK((*parts)[0].box_G.sizes().y() == Approx(d.finger_depth_m));
    CHECK((*parts)[0].solid.vertices.size() == 8);
  }
  GripperDimensions bad = d;
  bad.closed_width_m = 0.08;
  CHECK_THROWS_AS(GripperModel(bad), BadInput);
}

TEST_CASE("ConvexHull3d stays fast and contains its points where rounding breaks the horizon", "[planning][convex]") {
  // The recorded point set made the incremental hull run away (millions of faces, minutes).
  std::ifstream in(DataPath("tests/planning/data/unstable_hull_points.txt"));
  REQUIRE(in.good());
  std::vector<Eigen::Vector3d> pts;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Eigen::Vector3d p;
    REQUIRE(static_cast<bool>(s >> p.x() >> p.y() >> p.z()));
    pts.push_back(p);
  }
  REQUIRE(pts.size() == 238);
  const perception::TriangleMesh hull = ConvexHull3d(pts);
  CHECK(hull.triangles.size() <= 2 * pts.size());
  CHECK(hull.vertices.size() >= 8);
  // Every input point is inside (or on, within 0.1 mm) every face plane.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : hull.vertices) centre += v / static_cast<double>(hull.vertices.size());
  double worst = -1;
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d a = hull.vertices[t[0]], b = hull.vertices[t[1]], c = hull.vertices[t[2]];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-15) continue;
    n.normalize();
    if (n.dot(centre - a) > 0) n = -n;  // outward
    for (const auto& p : pts) worst = std::max(worst, n.dot(p - a));
  }
  CHECK(worst < 1e-4);
  // FCL takes it as a solid.
  const ConvexSolid solid = MakeConvexSolid(pts);
  CHECK(SignedDistance(At(solid), At(solid, Eigen::Vector3d(5, 0, 0)), 10.0, nullptr) > 4.0);
}
