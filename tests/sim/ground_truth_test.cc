#include <catch2/catch.hpp>

#include <set>

#include "common/error.h"
#include "sim/ground_truth.h"

using namespace declutter;

namespace {

sim::Scene TwoObjects() {
  sim::Scene s;
  s.world = WorldSpec();
  sim::SceneObject box;
  box.id = ObjectId(4);
  box.size_m = {0.06, 0.04, 0.05};
  box.position_m = {0.6, 0.1, 0.025};
  box.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  sim::SceneObject cyl;
  cyl.id = ObjectId(9);
  cyl.shape = sim::ShapeType::kCylinder;
  cyl.radius_m = 0.03;
  cyl.height_m = 0.08;
  cyl.position_m = {0.7, -0.1, 0.04};
  sim::SceneObject fallen = box;  // off the table: left out
  fallen.id = ObjectId(5);
  fallen.position_m = {1.5, 0.0, -0.7};
  s.objects = {box, cyl, fallen};
  return s;
}

}  // namespace

TEST_CASE("Ground truth: true hulls, visible points, table plane and outline", "[sim][ground_truth]") {
  const sim::Scene scene = TwoObjects();
  const perception::TabletopScene t = sim::GroundTruthTabletopScene(scene);
  CHECK(t.table.normal_B == Eigen::Vector3d::UnitZ());
  CHECK(t.table.Height(Eigen::Vector3d(0, 0, 0.1)) == Approx(0.1));
  REQUIRE(t.table_hull_B.size() == 4);
  REQUIRE(t.objects.size() == 2);
  CHECK(t.objects[0].id == ObjectId(4));
  CHECK(t.objects[1].id == ObjectId(9));
  const auto& box = t.objects[0];
  CHECK(box.hull.vertices.size() == 8);
  CHECK(box.hull.triangles.size() == 12);
  CHECK(box.box.extents_m.x() == Approx(0.06));
  CHECK(box.box.extents_m.y() == Approx(0.04));
  CHECK(box.box.extents_m.z() == Approx(0.05));
  CHECK(t.objects[1].hull.vertices.size() == 48);  // 24-sided prism
  // Closed meshes: each directed edge has its reverse.
  for (const auto& o : t.objects) {
    std::set<std::pair<int, int>> edges;
    for (const auto& tri : o.hull.triangles)
      for (int k = 0; k < 3; ++k) edges.insert({tri[k], tri[(k + 1) % 3]});
    for (const auto& [a, b] : edges) CHECK(edges.count({b, a}) == 1);
  }
  // Points: on the object's surface, none on the bottom face, on the top face.
  for (const auto& o : t.objects) {
    REQUIRE(o.points_B.size() > 50);
    double zmin = 1, zmax = -1;
    for (const auto& p : o.points_B) zmin = std::min(zmin, p.z()), zmax = std::max(zmax, p.z());
    CHECK(zmax == Approx(o.box.extents_m.z()));
    CHECK(zmin >= -1e-9);
  }
  const Eigen::Vector3d c = scene.objects[1].position_m;
  for (const auto& p : t.objects[1].points_B) {
    const double r = std::hypot(p.x() - c.x(), p.y() - c.y());
    CHECK(r <= 0.03 + 1e-9);
    // Side points face the camera (above the table centre): no point on the far side.
    if (p.z() < 0.079) CHECK((Eigen::Vector2d(p.x() - c.x(), p.y() - c.y())).dot(Eigen::Vector2d(0.65 - c.x(), 0 - c.y())) > -1e-9);
  }
  sim::GroundTruthConfig bad;
  bad.cylinder_sides = 3;
  CHECK_THROWS_AS(sim::GroundTruthTabletopScene(scene, bad), BadInput);
}
