// Kinematics and motions against the MuJoCo world: FK vs the MJCF sites, and grasp and push trials
// executed on the SimBackend with friction-only grasps (no rendering). The full 40-trial measurement
// per case is `declutter bench motion`; these cases run fewer trials each to stay fast.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "common/world_spec.h"
#include "control/kinematics.h"
#include "control/motion.h"
#include "control/time_parameterization.h"
#include "perception/depth_frame.h"
#include "sim/kinect.h"
#include "sim/sim_backend.h"
#include "sim/world.h"
#include "tools/motion_trials.h"

using namespace declutter;
using namespace declutter::control;

namespace {

sim::Scene EmptyScene() {
  sim::Scene s;
  s.name = "empty";
  s.world = DefaultWorldSpec();
  return s;
}

int CountGraspSuccesses(tools::TrialShape shape, int trials, std::uint64_t seed0) {
  const Kinematics kin;
  int ok = 0;
  for (int i = 0; i < trials; ++i) {
    const tools::TrialOutcome o = tools::RunGraspTrial(shape, seed0 + i, kin);
    INFO("seed " << seed0 + i << ": " << o.plan_failure << o.execution_failure);
    CHECK(o.planned);
    ok += o.success;
  }
  return ok;
}

int CountPushSuccesses(int k, int trials, std::uint64_t seed0) {
  const Kinematics kin;
  int ok = 0;
  for (int i = 0; i < trials; ++i) {
    const tools::TrialOutcome o = tools::RunPushTrial(k, seed0 + i, kin);
    INFO("seed " << seed0 + i << ": " << o.plan_failure << o.execution_failure << " displacement error "
                 << o.displacement_error_m << " m, yaw change " << o.yaw_change_rad << " rad");
    CHECK(o.planned);
    CHECK(o.max_tcp_error_m < 0.01);  // the TCP tracks the Cartesian push within 1 cm
    ok += o.success;
  }
  return ok;
}

}  // namespace

TEST_CASE("Kinematics FK agrees with MuJoCo's gripper_tcp and tool_plate sites and link bodies", "[control][sim]") {
  const Kinematics kin;
  sim::SimWorld world(EmptyScene());
  Rng rng(21);
  const mjModel* m = world.model();
  for (int k = 0; k < 50; ++k) {
    JointVector q;
    for (int i = 0; i < kNumJoints; ++i) q[i] = rng.Uniform(kin.limits().lower_rad[i], kin.limits().upper_rad[i]);
    world.ResetArm(q);
    world.Forward();
    const Eigen::Isometry3d a = kin.Tcp(q), b = world.X_BTcp();
    REQUIRE((a.translation() - b.translation()).norm() < 1e-6);
    REQUIRE((a.linear() - b.linear()).norm() < 1e-6);
    REQUIRE((kin.ToolPlate(q).translation() - world.X_BToolPlate().translation()).norm() < 1e-6);
    const auto frames = kin.LinkFrames(q);
    for (int f = 1; f <= kNumJoints; ++f) {
      const int body = mj_name2id(m, mjOBJ_BODY, kin.frame_names()[f].c_str());
      REQUIRE(body >= 0);
      const Eigen::Vector3d p(world.data()->xpos[3 * body], world.data()->xpos[3 * body + 1],
                              world.data()->xpos[3 * body + 2]);
      REQUIRE((frames[f].translation() - p).norm() < 1e-6);
    }
  }
}

TEST_CASE("SimBackend refuses a trajectory that does not start at the arm, and tracks one that does", "[control][sim]") {
  sim::SimWorld world(EmptyScene());
  sim::SimBackend backend(&world);
  const JointVector q0 = backend.joints();
  JointVector far = q0;
  far[0] += 0.5;
  const JointTrajectory bad = control::MinimumJerkMove(far, far, 1.0, 1.0);
  const ExecutionReport refused = backend.execute(bad);
  CHECK_FALSE(refused.reached);
  CHECK(refused.message.find("away from the current joints") != std::string::npos);
  CHECK((backend.joints() - q0).norm() < 1e-9);  // it did not move
  const JointTrajectory good = control::MinimumJerkMove(q0, far, 1.0, 1.0);
  const ExecutionReport r = backend.execute(good);
  CHECK(r.reached);
  CHECK(r.duration_s >= good.duration_s());
  CHECK(r.max_tracking_error_rad < 0.05);
  CHECK((backend.joints() - far).cwiseAbs().maxCoeff() < 0.02);
  const ExecutionReport h = backend.home();
  CHECK(h.reached);
  CHECK((backend.joints() - q0).cwiseAbs().maxCoeff() < 0.02);
  const GripperReport closed = backend.gripper(GripperCommand::kClose);
  CHECK_FALSE(closed.holding);  // nothing between the fingers
  CHECK(closed.opening_m < world.gripper().closed_width_m + 0.002);
  const GripperReport open = backend.gripper(GripperCommand::kOpen);
  CHECK(open.opening_m > world.gripper().opening_width_m - 0.002);
  CHECK_THROWS_AS(backend.sense(), Error);  // built without a renderer
}

TEST_CASE("An unreachable grasp is reported infeasible and the arm does not move", "[control][sim]") {
  const Kinematics kin;
  sim::Scene scene = EmptyScene();
  sim::SceneObject o;
  o.id = ObjectId{0};
  o.size_m = Eigen::Vector3d(0.05, 0.05, 0.05);
  o.position_m = Eigen::Vector3d(1.02, 0.45, 0.0255);  // far table corner, 1.1 m from the J1 axis
  scene.objects.push_back(o);
  sim::SimWorld world(scene);
  sim::SimBackend backend(&world);
  const JointVector q0 = backend.joints();
  const GraspTarget g = tools::TopGrasp(o, world.ObjectPose(0), world.gripper());
  const MotionResult r = PlanGrasp(kin, scene.world, g, q0);
  CHECK(r.status == MotionStatus::kIkFailure);
  CHECK(r.segment == "grasp");
  CHECK_FALSE(r.reason.empty());
  const MotionExecution ex = ExecuteMotion(r.motion, &backend);  // nothing to do
  CHECK(ex.completed);
  CHECK((backend.joints() - q0).norm() < 1e-9);
}

TEST_CASE("Grasp trials: isolated 5 cm box into the bin", "[control][sim]") {
  CHECK(CountGraspSuccesses(tools::TrialShape::kCube, 10, 101) >= 10);  // >= 95%
}

TEST_CASE("Grasp trials: lying 6x15x6 cm box into the bin", "[control][sim]") {
  CHECK(CountGraspSuccesses(tools::TrialShape::kLyingBox, 10, 201) >= 10);  // >= 95%
}

TEST_CASE("Grasp trials: cylinder into the bin", "[control][sim]") {
  CHECK(CountGraspSuccesses(tools::TrialShape::kCylinder, 10, 301) >= 10);  // >= 95%
}

TEST_CASE("Push trials: 5 cm box 10 cm along +x and -x", "[control][sim]") {
  CHECK(CountPushSuccesses(0, 6, 401) + CountPushSuccesses(1, 6, 411) >= 11);  // >= 90%
}

TEST_CASE("Push trials: 5 cm box 10 cm along +y and -y", "[control][sim]") {
  CHECK(CountPushSuccesses(2, 6, 421) + CountPushSuccesses(3, 6, 431) >= 11);  // >= 90%
}

TEST_CASE("SimBackend::sense brings the arm home and renders a Kinect frame without the arm in it", "[control][sim]") {
  sim::Scene scene = EmptyScene();
  sim::SceneObject o;
  o.id = ObjectId{3};
  o.size_m = Eigen::Vector3d(0.05, 0.05, 0.05);
  o.position_m = Eigen::Vector3d(0.6, 0.0, 0.0255);
  scene.objects.push_back(o);
  sim::SimWorld world(scene);
  sim::KinectConfig kc;
  kc.rgb = false;
  sim::SyntheticKinect kinect(world.model(), kc, 5);
  sim::SimBackend backend(&world, {}, sim::KinectSense(&kinect));
  // Move the arm away from home first: sense() must bring it back before capturing.
  JointVector q = backend.joints();
  JointVector away = q;
  away << 0.0, 0.3, 0.0, 1.5, 0.0, 0.5, 0.0;
  REQUIRE(backend.execute(control::MinimumJerkMove(q, away, 1.0, 1.0)).reached);
  const perception::DepthFrame f = backend.sense();
  CHECK((backend.joints() - HomeJoints(scene.world)).cwiseAbs().maxCoeff() < 0.02);
  REQUIRE(f.labels.size() == static_cast<std::size_t>(f.intrinsics.width * f.intrinsics.height));
  int object_px = 0, robot_px = 0;
  for (std::int32_t l : f.labels) {
    object_px += l == 3;
    robot_px += l == perception::kLabelRobot;
  }
  CHECK(object_px > 100);
  CHECK(robot_px == 0);
}

TEST_CASE("A light, narrow cylinder released at each of the bin's four drop points stays in the bin", "[control][sim]") {
  // The lightest, narrowest cylinder the generator makes (r 2.1 cm, 50 g): it bounces and rolls
  // after the drop, and must neither sink through the bin floor nor roll out under the walls.
  const Kinematics kin;
  for (int k = 0; k < 4; ++k) {
    sim::Scene scene = EmptyScene();
    sim::SceneObject o;
    o.id = ObjectId(0);
    o.shape = sim::ShapeType::kCylinder;
    o.radius_m = 0.021;
    o.height_m = 0.08;
    o.mass_kg = 0.05;
    o.friction = 0.6;
    o.position_m = Eigen::Vector3d(0.45, -0.05 + 0.05 * k, 0.5 * o.height_m);
    scene.objects.push_back(o);
    sim::SimWorld world(scene);
    world.Settle(1.0, 0.01);
    sim::SimBackend backend(&world);
    GraspTarget g = tools::TopGrasp(o, world.ObjectPose(0), world.gripper());
    g.drop_offset_m = scene.world.bin.DropOffset(k);
    const MotionResult m = PlanGrasp(kin, scene.world, g, backend.joints());
    REQUIRE(m.ok());
    const MotionExecution ex = ExecuteMotion(m.motion, &backend);
    INFO("drop point " << k << " (" << g.drop_offset_m.transpose() << ")");
    CHECK(ex.completed);
    CHECK(ex.held_after_close);
    world.Settle(2.0, 0.01);
    CHECK(scene.world.bin.Contains(world.ObjectPose(0).translation()));
  }
}

namespace {

/// Where a grasped object sits in the TCP frame.
Eigen::Vector3d ObjectInTcp(const sim::SimWorld& world) {
  return world.X_BTcp().inverse() * world.ObjectPose(0).translation();
}

/// Grasps `o` (alone on the table) with the top grasp and plays the motion step by step; returns how
/// far the object moved in the fingers between the end of the lift and the release over the bin [m],
/// and sets *in_bin.
double CarrySlip(const sim::SceneObject& o, const MotionConfig& cfg, bool* in_bin) {
  const Kinematics kin;
  sim::Scene scene = EmptyScene();
  scene.objects.push_back(o);
  sim::SimWorld world(scene);
  world.Settle(1.0, 0.01);
  sim::SimBackend backend(&world);
  const GraspTarget g = tools::TopGrasp(o, world.ObjectPose(0), world.gripper());
  const MotionResult m = PlanGrasp(kin, scene.world, g, backend.joints(), cfg);
  REQUIRE(m.ok());
  Eigen::Vector3d lifted = Eigen::Vector3d::Zero();
  double slip = 0;
  for (const MotionStep& s : m.motion.steps) {
    if (s.kind == MotionStep::Kind::kGripper) {
      if (s.segment == "release") slip = (ObjectInTcp(world) - lifted).norm();
      backend.gripper(s.gripper);
      continue;
    }
    REQUIRE(backend.execute(s.trajectory).reached);
    if (s.segment == "lift") lifted = ObjectInTcp(world);
  }
  world.Settle(2.0, 0.01);
  *in_bin = scene.world.bin.Contains(world.ObjectPose(0).translation());
  return slip;
}

sim::SceneObject LightObject(sim::ShapeType shape, const Eigen::Vector3d& p, double yaw_rad, double friction) {
  sim::SceneObject o;
  o.id = ObjectId(0);
  o.shape = shape;
  o.mass_kg = 0.05;
  o.friction = friction;
  o.position_m = p;
  o.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return o;
}

}  // namespace

TEST_CASE("Light objects grasped at the far side of the table are carried to the bin without slipping", "[control][sim]") {
  // Objects of the bench's episodes (seeds 82, 58, 45, 2) that the fingers closed on and lost on the
  // way: 50 g, held by their top 2 cm, carried 2.4 rad around J1 to the bin. With the pads' contact
  // softness averaged with the objects' (15 ms) they crept 3-12 mm toward the fingertips during the
  // carry (and in the episodes, grasped a little higher, slid out); with the pads' own 5 ms, < 3 mm.
  std::vector<sim::SceneObject> objects;
  sim::SceneObject c82 = LightObject(sim::ShapeType::kCylinder, {0.340, 0.399, 0.020}, 1.70, 0.79);
  c82.radius_m = 0.021;
  c82.height_m = 0.040;
  objects.push_back(c82);
  sim::SceneObject c58 = LightObject(sim::ShapeType::kCylinder, {0.323, 0.464, 0.0375}, 1.28, 0.53);
  c58.radius_m = 0.022;
  c58.height_m = 0.075;
  objects.push_back(c58);
  sim::SceneObject c45 = LightObject(sim::ShapeType::kCylinder, {0.378, 0.406, 0.024}, 2.76, 0.64);
  c45.radius_m = 0.022;
  c45.height_m = 0.048;
  objects.push_back(c45);
  sim::SceneObject b2 = LightObject(sim::ShapeType::kBox, {0.357, 0.413, 0.0355}, 1.00, 0.91);
  b2.size_m = Eigen::Vector3d(0.043, 0.059, 0.071);
  objects.push_back(b2);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    bool in_bin = false;
    const double slip = CarrySlip(objects[i], MotionConfig{}, &in_bin);
    INFO("object " << i << ": slipped " << slip << " m in the fingers");
    CHECK(slip < 0.005);
    CHECK(in_bin);
  }
}

TEST_CASE("The bin's drop points spread over its floor, inside the walls", "[control]") {
  const BinSpec bin = DefaultWorldSpec().bin;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector2d d = bin.DropOffset(k);
    CHECK(d == bin.DropOffset(k + 4));
    CHECK(std::abs(d.x()) == Approx(0.25 * (bin.outer_size_m.x() - 2 * bin.wall_thickness_m)));
    CHECK(std::abs(d.y()) == Approx(0.25 * (bin.outer_size_m.y() - 2 * bin.wall_thickness_m)));
    if (k < 4)
      for (int j = 0; j < k; ++j) CHECK((bin.DropOffset(j) - d).norm() > 0.05);
  }
}
