#pragma once
/// @file
/// Grasp and push trials in simulation (issue 7): one isolated object at a seeded random reachable
/// pose, a top-down grasp or a push built by control/motion.h, played on a SimBackend, judged by the
/// simulator's ground truth. Header-only; used by `declutter bench motion` and tests/control.
/// (It joins control and sim, so it lives with the tools that link both.)

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <string>

#include "common/gripper_dimensions.h"
#include "common/rng.h"
#include "common/world_spec.h"
#include "control/kinematics.h"
#include "control/motion.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#include "sim/world.h"

namespace declutter::tools {

/// The test objects of issue 7.
enum class TrialShape { kCube, kLyingBox, kCylinder };

inline const char* ToString(TrialShape s) {
  switch (s) {
    case TrialShape::kCube: return "box 5x5x5 cm";
    case TrialShape::kLyingBox: return "lying box 6x15x6 cm";
    case TrialShape::kCylinder: return "cylinder r 2.5 cm h 10 cm";
  }
  return "?";
}

/// An object of `shape` resting on the table at a random position in the top-down reachable band
/// (0.40-0.70 m from the J1 axis, azimuth within +-0.5 rad) with a random yaw.
inline sim::SceneObject RandomTrialObject(TrialShape shape, const WorldSpec& world, Rng* rng) {
  sim::SceneObject o;
  o.id = ObjectId{0};
  o.mass_kg = 0.2;
  o.friction = 0.8;
  o.rgba = Eigen::Vector4d(0.8, 0.3, 0.2, 1);
  double height = 0.05;
  switch (shape) {
    case TrialShape::kCube: o.shape = sim::ShapeType::kBox; o.size_m = Eigen::Vector3d(0.05, 0.05, 0.05); break;
    case TrialShape::kLyingBox: o.shape = sim::ShapeType::kBox; o.size_m = Eigen::Vector3d(0.15, 0.06, 0.06); height = 0.06; break;
    case TrialShape::kCylinder: o.shape = sim::ShapeType::kCylinder; o.radius_m = 0.025; o.height_m = 0.10; height = 0.10; break;
  }
  const double r = rng->Uniform(0.40, 0.70);
  const double az = rng->Uniform(-0.5, 0.5);
  const double yaw = rng->Uniform(-M_PI, M_PI);
  o.position_m = Eigen::Vector3d(r * std::cos(az), r * std::sin(az), world.table.top_z_m + 0.5 * height + 0.0005);
  o.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return o;
}

/// TCP pose pointing straight down at p, closing axis x at `yaw` about B's z.
inline Eigen::Isometry3d TopDownPose(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = p;
  return X;
}

/// Height of an upright object's top face above its centre.
inline double HalfHeight(const sim::SceneObject& o) {
  return o.shape == sim::ShapeType::kBox ? 0.5 * o.size_m.z() : 0.5 * o.height_m;
}

/// The top-down grasp of the thesis (§2.4): TCP half the finger length below the top face, closing
/// across the object's short horizontal axis (for a box its body y when x is longer, else x).
inline control::GraspTarget TopGrasp(const sim::SceneObject& o, const Eigen::Isometry3d& X_BO, const GripperDimensions& g) {
  const Eigen::Vector3d ex = X_BO.linear().col(0);
  double yaw = std::atan2(ex.y(), ex.x());
  if (o.shape == sim::ShapeType::kBox && o.size_m.x() > o.size_m.y()) yaw += M_PI / 2;  // close across y
  // Of the two equivalent yaws (x and -x), the one nearer zero keeps J7 mid-range.
  while (yaw > M_PI / 2) yaw -= M_PI;
  while (yaw < -M_PI / 2) yaw += M_PI;
  const double top = X_BO.translation().z() + HalfHeight(o);
  control::GraspTarget t;
  t.X_BG = TopDownPose(Eigen::Vector3d(X_BO.translation().x(), X_BO.translation().y(),
                                       std::max(top - 0.5 * g.finger_length_m, 0.01)), yaw);
  t.pregrasp_distance_m = 0.10;
  return t;
}

/// Push of an upright box along its body axis `k` (0: +x, 1: -x, 2: +y, 3: -y) by `length_m`: the
/// closed fingers (closing axis along the push) start gap_m behind the face, their tips
/// finger_length_m below the top (at least 1.5 cm above the table), thesis §2.5.
inline control::PushTarget BoxPush(const sim::SceneObject& o, const Eigen::Isometry3d& X_BO, int k, double length_m,
                                   const GripperDimensions& g, const WorldSpec& world) {
  const Eigen::Vector3d ax = X_BO.linear().col(k / 2 < 1 ? 0 : 1);
  Eigen::Vector3d dir = (k % 2 == 0 ? 1.0 : -1.0) * Eigen::Vector3d(ax.x(), ax.y(), 0).normalized();
  const double half = 0.5 * (k / 2 < 1 ? o.size_m.x() : o.size_m.y());
  control::PushTarget p;
  p.gap_m = 0.03;
  p.push_length_m = length_m;
  p.direction_B = dir;
  const double reach = 0.5 * g.closed_width_m + g.finger_thickness_m;  // TCP to the leading finger's face
  const double top = X_BO.translation().z() + HalfHeight(o);
  const double z = std::max(top - g.finger_length_m, world.table.top_z_m + 0.015);
  Eigen::Vector3d start = X_BO.translation() - dir * (half + reach + p.gap_m);
  start.z() = z;
  // Of the two yaws with x along the push direction, the one nearer zero.
  double yaw = std::atan2(dir.y(), dir.x());
  while (yaw > M_PI / 2) yaw -= M_PI;
  while (yaw < -M_PI / 2) yaw += M_PI;
  p.X_BG_start = TopDownPose(start, yaw);
  return p;
}

/// Outcome of one trial.
struct TrialOutcome {
  bool planned = false;            ///< the motion could be built
  std::string plan_failure;        ///< why not
  bool executed = false;           ///< the backend completed every step
  std::string execution_failure;   ///< which step failed and why
  bool success = false;            ///< grasp: object in the bin; push: displacement and yaw within tolerance
  double plan_ms = 0;              ///< time to build the motion (IK included)
  double simulated_s = 0;          ///< simulated time of the execution
  double wall_s = 0;               ///< wall time of the execution
  double displacement_error_m = 0; ///< push: |actual - commanded displacement|
  double yaw_change_rad = 0;       ///< push: |yaw change|
  double max_tcp_error_m = 0;      ///< push: largest TCP tracking error during the push segment
};

/// Grasps one object of `shape` and drops it into the bin.
inline TrialOutcome RunGraspTrial(TrialShape shape, std::uint64_t seed, const control::Kinematics& kin,
                                  const control::MotionConfig& cfg = {}) {
  TrialOutcome out;
  Rng rng(seed);
  sim::Scene scene;
  scene.name = "grasp_trial";
  scene.world = DefaultWorldSpec();
  scene.objects.push_back(RandomTrialObject(shape, scene.world, &rng));
  sim::SimWorld world(scene);
  world.Settle(1.0, 0.01);
  const GripperDimensions& g = world.gripper();
  const control::GraspTarget grasp = TopGrasp(scene.objects[0], world.ObjectPose(0), g);
  sim::SimBackend backend(&world);
  const auto t0 = std::chrono::steady_clock::now();
  const control::MotionResult m = control::PlanGrasp(kin, scene.world, grasp, backend.joints(), cfg);
  out.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.planned = m.ok();
  if (!m.ok()) {
    out.plan_failure = m.segment + ": " + m.reason;
    return out;
  }
  const control::MotionExecution ex = control::ExecuteMotion(m.motion, &backend);
  out.executed = ex.completed;
  if (!ex.completed) out.execution_failure = ex.failed_segment + ": " + ex.message;
  world.Settle(2.0, 0.01);
  out.simulated_s = backend.simulated_s();
  out.wall_s = backend.wall_s();
  out.success = scene.world.bin.Contains(world.ObjectPose(0).translation());
  return out;
}

/// Pushes an isolated 5 cm cube by `length_m` along its body direction k (see BoxPush).
inline TrialOutcome RunPushTrial(int k, std::uint64_t seed, const control::Kinematics& kin, double length_m = 0.10,
                                 const control::MotionConfig& cfg = {}) {
  TrialOutcome out;
  Rng rng(seed);
  sim::Scene scene;
  scene.name = "push_trial";
  scene.world = DefaultWorldSpec();
  scene.objects.push_back(RandomTrialObject(TrialShape::kCube, scene.world, &rng));
  sim::SimWorld world(scene);
  world.Settle(1.0, 0.01);
  const GripperDimensions& g = world.gripper();
  const Eigen::Isometry3d X0 = world.ObjectPose(0);
  const control::PushTarget push = BoxPush(scene.objects[0], X0, k, length_m, g, scene.world);
  sim::SimBackendConfig bc;
  bc.record_trace = true;
  sim::SimBackend backend(&world, bc);
  const auto t0 = std::chrono::steady_clock::now();
  const control::MotionResult m = control::PlanPush(kin, scene.world, push, backend.joints(), cfg);
  out.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.planned = m.ok();
  if (!m.ok()) {
    out.plan_failure = m.segment + ": " + m.reason;
    return out;
  }
  // Play step by step so that the push segment's TCP tracking can be measured from its trace.
  out.executed = true;
  for (const control::MotionStep& s : m.motion.steps) {
    if (s.kind == control::MotionStep::Kind::kGripper) {
      backend.gripper(s.gripper);
      continue;
    }
    const control::ExecutionReport r = backend.execute(s.trajectory);
    if (s.segment == "push") {
      for (const sim::TraceSample& t : backend.trace()) {
        const double e = (kin.Tcp(t.q).translation() - kin.Tcp(t.q_reference).translation()).norm();
        out.max_tcp_error_m = std::max(out.max_tcp_error_m, e);
      }
    }
    if (!r.reached) {
      out.executed = false;
      out.execution_failure = s.segment + ": " + r.message;
      break;
    }
  }
  world.Settle(2.0, 0.01);
  out.simulated_s = backend.simulated_s();
  out.wall_s = backend.wall_s();
  const Eigen::Isometry3d X1 = world.ObjectPose(0);
  const Eigen::Vector3d moved = X1.translation() - X0.translation();
  const Eigen::Vector3d want = push.direction_B * length_m;
  out.displacement_error_m = Eigen::Vector2d(moved.x() - want.x(), moved.y() - want.y()).norm();
  const Eigen::Vector3d a = X0.linear().col(0), b = X1.linear().col(0);
  double dyaw = std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x());
  while (dyaw > M_PI) dyaw -= 2 * M_PI;
  while (dyaw < -M_PI) dyaw += 2 * M_PI;
  // A cube's yaw is defined modulo 90 degrees.
  while (dyaw > M_PI / 4) dyaw -= M_PI / 2;
  while (dyaw < -M_PI / 4) dyaw += M_PI / 2;
  out.yaw_change_rad = std::abs(dyaw);
  out.success = out.executed && out.displacement_error_m <= 0.02 && out.yaw_change_rad < 15.0 * M_PI / 180.0;
  return out;
}

}  // namespace declutter::tools
