// GripperModel against the compiled MuJoCo world: both are built from models/gripper.json, and the
// boxes must agree (DESIGN.md "One source of truth").

#include <catch2/catch.hpp>

#include <mujoco/mujoco.h>

#include "common/gripper_dimensions.h"
#include "planning/gripper_model.h"
#include "sim/world.h"

using namespace declutter;

namespace {

// The box of geom `name` in the frame of site `site` (axis-aligned there: the gripper's geoms are).
Eigen::AlignedBox3d GeomBoxInSite(const mjModel* m, const mjData* d, const char* name, const char* site) {
  const int g = mj_name2id(m, mjOBJ_GEOM, name);
  const int s = mj_name2id(m, mjOBJ_SITE, site);
  REQUIRE(g >= 0);
  REQUIRE(s >= 0);
  REQUIRE(m->geom_type[g] == mjGEOM_BOX);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_BG(d->geom_xmat + 9 * g);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_BS(d->site_xmat + 9 * s);
  const Eigen::Vector3d p_BG(d->geom_xpos + 3 * g), p_BS(d->site_xpos + 3 * s);
  const Eigen::Vector3d half(m->geom_size + 3 * g);
  Eigen::AlignedBox3d box;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(), k & 4 ? half.z() : -half.z());
    box.extend(R_BS.transpose() * (p_BG + R_BG * c - p_BS));
  }
  return box;
}

void CheckParts(const mjModel* m, const mjData* d, const std::vector<planning::GripperPart>& parts) {
  for (const auto& part : parts) {
    const std::string geom = "gripper_" + part.name;
    const Eigen::AlignedBox3d mj = GeomBoxInSite(m, d, geom.c_str(), "gripper_tcp");
    INFO(part.name << ": MuJoCo " << mj.min().transpose() << " .. " << mj.max().transpose() << ", model "
                   << part.box_G.min().transpose() << " .. " << part.box_G.max().transpose());
    CHECK((mj.min() - part.box_G.min()).norm() < 1e-6);
    CHECK((mj.max() - part.box_G.max()).norm() < 1e-6);
  }
}

}  // namespace

TEST_CASE("GripperModel's open and closed boxes are the MuJoCo gripper's geoms in the TCP frame",
          "[planning][gripper][mujoco]") {
  sim::Scene scene;
  scene.name = "empty";
  scene.world = DefaultWorldSpec();
  sim::SimWorld world(scene);
  const mjModel* m = world.model();
  mjData* d = world.data();
  const GripperDimensions dims = DefaultGripperDimensions();
  const planning::GripperModel gripper(dims);
  const int left = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "gripper_left")];
  const int right = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "gripper_right")];
  d->qpos[left] = d->qpos[right] = 0.0;  // closed
  world.Forward();
  CheckParts(m, d, gripper.closed());
  d->qpos[left] = d->qpos[right] = 0.5 * (dims.opening_width_m - dims.closed_width_m);  // open
  world.Forward();
  CheckParts(m, d, gripper.open());
}
