// GripperModel against the compiled MuJoCo world: both are built from models/gripper.json, and the
// boxes must agree (docs/architecture.md "One source of truth").

#include <catch2/catch.hpp>

#include <mujoco/mujoco.h>

#include "common/gripper_dimensions.h"
#include "common/world_spec.h"
#include "control/ik.h"
#include "control/kinematics.h"
#include "control/motion.h"
#include "planning/gripper_model.h"
#include "sim/world.h"

using namespace declutter;

namespace {

// The box of geom g in the frame of site `site` (its bounding box there; exact for the gripper's
// geoms, which are axis-aligned in it).
Eigen::AlignedBox3d GeomBoxInSite(const mjModel* m, const mjData* d, int g, const char* site) {
  const int s = mj_name2id(m, mjOBJ_SITE, site);
  REQUIRE(g >= 0);
  REQUIRE(s >= 0);
  REQUIRE((m->geom_type[g] == mjGEOM_BOX || m->geom_type[g] == mjGEOM_CYLINDER));
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_BG(d->geom_xmat + 9 * g);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_BS(d->site_xmat + 9 * s);
  const Eigen::Vector3d p_BG(d->geom_xpos + 3 * g), p_BS(d->site_xpos + 3 * s);
  // A cylinder (radius, half-length) by its enclosing box.
  const Eigen::Vector3d half = m->geom_type[g] == mjGEOM_BOX
                                   ? Eigen::Vector3d(m->geom_size + 3 * g)
                                   : Eigen::Vector3d(m->geom_size[3 * g], m->geom_size[3 * g], m->geom_size[3 * g + 1]);
  Eigen::AlignedBox3d box;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(), k & 4 ? half.z() : -half.z());
    box.extend(R_BS.transpose() * (p_BG + R_BG * c - p_BS));
  }
  return box;
}

void CheckParts(const mjModel* m, const mjData* d, const std::vector<planning::GripperPart>& parts) {
  for (const auto& part : parts) {
    if (part.name == "wrist") continue;  // the arm's, not a gripper geom: see the next test
    const std::string geom = "gripper_" + part.name;
    const Eigen::AlignedBox3d mj = GeomBoxInSite(m, d, mj_name2id(m, mjOBJ_GEOM, geom.c_str()), "gripper_tcp");
    INFO(part.name << ": MuJoCo " << mj.min().transpose() << " .. " << mj.max().transpose() << ", model "
                   << part.box_G.min().transpose() << " .. " << part.box_G.max().transpose());
    CHECK((mj.min() - part.box_G.min()).norm() < 1e-6);
    CHECK((mj.max() - part.box_G.max()).norm() < 1e-6);
  }
}

// The world without objects.
sim::Scene EmptyScene() {
  sim::Scene scene;
  scene.name = "empty";
  scene.world = DefaultWorldSpec();
  return scene;
}

}  // namespace

TEST_CASE("GripperModel's open and closed boxes are the MuJoCo gripper's geoms in the TCP frame",
          "[planning][gripper][mujoco]") {
  sim::SimWorld world(EmptyScene());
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

TEST_CASE("GripperModel's wrist box holds the WAM's wrist links of top-down poses", "[planning][gripper][mujoco]") {
  sim::SimWorld world(EmptyScene());
  const mjModel* m = world.model();
  mjData* d = world.data();
  const planning::GripperModel gripper(DefaultGripperDimensions());
  const planning::GripperPart& wrist = gripper.open().back();
  REQUIRE(wrist.name == "wrist");
  const control::Kinematics kin;
  const control::JointVector home = control::HomeJoints(DefaultWorldSpec());
  int checked = 0;
  // Top-down TCP poses near and far on the table, turned about the tool axis.
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.40, -0.20, 0.05), Eigen::Vector3d(0.60, 0.10, 0.10),
                                  Eigen::Vector3d(0.80, 0.30, 0.05), Eigen::Vector3d(0.50, 0.40, 0.15)}) {
    for (const double yaw : {0.0, 0.8, 1.6, 2.4}) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
      X.translation() = p;
      const control::IkResult ik = control::SolveIk(kin, X, home);
      if (!ik.solved()) continue;
      world.ResetArm(ik.q);
      world.Forward();
      for (const char* body : {"wrist_palm_link", "wrist_pitch_link", "wrist_yaw_link"}) {
        const int b = mj_name2id(m, mjOBJ_BODY, body);
        REQUIRE(b >= 0);
        for (int g = 0; g < m->ngeom; ++g) {
          if (m->geom_bodyid[g] != b || m->geom_contype[g] == 0) continue;
          const Eigen::AlignedBox3d box = GeomBoxInSite(m, d, g, "gripper_tcp");
          INFO(body << " at " << p.transpose() << " yaw " << yaw << ": " << box.min().transpose() << " .. "
                    << box.max().transpose() << " vs wrist " << wrist.box_G.min().transpose() << " .. "
                    << wrist.box_G.max().transpose());
          // Within the envelope (1 mm for rounding), or inside the palm below it.
          Eigen::AlignedBox3d envelope = wrist.box_G;
          envelope.extend(Eigen::Vector3d(wrist.box_G.min().x(), wrist.box_G.min().y(), gripper.open()[2].box_G.max().z()));
          CHECK(envelope.exteriorDistance(box.min()) < 1e-3);
          CHECK(envelope.exteriorDistance(box.max()) < 1e-3);
          ++checked;
        }
      }
    }
  }
  CHECK(checked >= 24);
}
