#include <catch2/catch.hpp>

#include <cmath>

#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "common/rng.h"
#include "common/world_spec.h"
#include "control/kinematics.h"
#include "control/motion.h"
#include "control/time_parameterization.h"

using namespace declutter;
using namespace declutter::control;

namespace {

/// TCP pointing straight down, closing axis at `yaw` in the table plane.
Eigen::Isometry3d TopDown(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = p;
  return X;
}

/// Checks every trajectory of a motion: continuous from step to step, within limits, timed within
/// the velocity limits; returns the TCP poses at each trajectory's end.
void CheckMotion(const Kinematics& kin, const Motion& m, const JointVector& q0, const MotionConfig& cfg) {
  JointVector q = q0;
  for (const MotionStep& s : m.steps) {
    if (s.kind != MotionStep::Kind::kTrajectory) continue;
    const JointTrajectory& t = s.trajectory;
    REQUIRE(t.size() >= 2);
    CHECK((t.position.front() - q).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(t.time_s.front() == 0.0);
    for (std::size_t i = 0; i < t.size(); ++i) {
      REQUIRE(kin.limits().Contains(t.position[i], 1e-9));
      CHECK(t.velocity[i].cwiseAbs().maxCoeff() <= cfg.joint_velocity_rad_per_s * 1.0001);
      if (i > 0) REQUIRE(t.time_s[i] > t.time_s[i - 1]);
    }
    CHECK(t.velocity.front().isZero(0.0));
    CHECK(t.velocity.back().isZero(0.0));
    q = t.position.back();
  }
}

}  // namespace

TEST_CASE("Time parameterisation respects velocity, acceleration and Cartesian limits", "[control]") {
  JointVector a = JointVector::Zero(), b = JointVector::Zero();
  b[0] = 2.0;
  b[3] = -1.0;
  TimingLimits lim;
  const JointTrajectory t = TimeParameterize(JointLine(a, b, 0.05), {}, lim);
  // A 2 rad move at 1 rad/s and 1 rad/s^2: trapezoid of 1 s ramps + 1 s cruise = 3 s.
  CHECK(t.duration_s() == Approx(3.0).epsilon(0.02));
  double vmax = 0;
  for (const auto& v : t.velocity) vmax = std::max(vmax, v.cwiseAbs().maxCoeff());
  CHECK(vmax == Approx(1.0).epsilon(1e-6));
  // Sampled reference: positions continuous, accelerations bounded.
  JointVector q, dq, q_prev, dq_prev;
  TrajectoryReference(t, 0.0, &q_prev, &dq_prev);
  const double h = 0.002;
  for (double s = h; s <= t.duration_s(); s += h) {
    TrajectoryReference(t, s, &q, &dq);
    CHECK((dq - dq_prev).cwiseAbs().maxCoeff() / h <= 1.0 + 1e-3);
    q_prev = q;
    dq_prev = dq;
  }
  TrajectoryReference(t, 100.0, &q, &dq);
  CHECK((q - b).norm() < 1e-12);
  // Cartesian limit: 10 pieces of 1 cm at 5 cm/s take at least 2 s.
  std::vector<JointVector> wp;
  std::vector<double> arc;
  for (int i = 0; i <= 10; ++i) wp.push_back(JointVector::Constant(0.001 * i));
  arc.assign(10, 0.01);
  lim.cartesian_speed_m_per_s = 0.05;
  const JointTrajectory c = TimeParameterize(wp, arc, lim);
  CHECK(c.duration_s() >= 2.0);
  CHECK(c.duration_s() < 2.5);  // the ramps at both ends take one piece each
}

TEST_CASE("Grasp motion: straight approach and lift, over the bin, home", "[control]") {
  const Kinematics kin;
  const WorldSpec world = DefaultWorldSpec();
  const MotionConfig cfg;
  const JointVector home = HomeJoints(world);
  GraspTarget g;
  g.X_BG = TopDown(Eigen::Vector3d(0.55, 0.05, 0.03), 0.3);
  const MotionResult r = PlanGrasp(kin, world, g, home, cfg);
  INFO(r.reason);
  REQUIRE(r.ok());
  CheckMotion(kin, r.motion, home, cfg);
  std::vector<std::string> names;
  for (const auto& s : r.motion.steps) names.push_back(s.segment);
  CHECK(names == std::vector<std::string>{"open", "pregrasp", "descent", "approach", "close", "lift", "bin", "release", "home"});
  // The joint move ends grasp_above_m straight above the pre-grasp; the descent and the approach
  // are one vertical line: every waypoint's TCP lies on it, pointing down.
  const JointTrajectory& to_above = r.motion.steps[1].trajectory;
  CHECK((kin.Tcp(to_above.position.back()).translation() - g.X_BP().translation() -
         Eigen::Vector3d(0, 0, cfg.grasp_above_m)).norm() < 1e-4);
  const JointTrajectory& descent = r.motion.steps[2].trajectory;
  const JointTrajectory& approach = r.motion.steps[3].trajectory;
  std::vector<JointVector> line = descent.position;
  line.insert(line.end(), approach.position.begin(), approach.position.end());
  for (const JointVector& q : line) {
    const Eigen::Isometry3d X = kin.Tcp(q);
    CHECK(std::abs(X.translation().x() - 0.55) < 1e-4);
    CHECK(std::abs(X.translation().y() - 0.05) < 1e-4);
    CHECK(X.linear().col(2).z() < -0.9999);
  }
  CHECK((kin.Tcp(approach.position.front()).translation() - g.X_BP().translation()).norm() < 1e-4);
  CHECK((kin.Tcp(approach.position.back()).translation() - g.X_BG.translation()).norm() < 1e-4);
  // 10 cm at 5 cm/s.
  CHECK(approach.duration_s() >= 2.0);
  const JointTrajectory& lift = r.motion.steps[5].trajectory;
  CHECK(kin.Tcp(lift.position.back()).translation().z() == Approx(0.33).margin(1e-4));
  const Eigen::Vector3d p_bin = kin.Tcp(r.motion.steps[6].trajectory.position.back()).translation();
  CHECK(world.bin.Contains(Eigen::Vector3d(p_bin.x(), p_bin.y(), world.bin.floor_z_m + 0.01)));
  CHECK(p_bin.z() == Approx(world.bin.drop_height_m).margin(1e-4));
  CHECK((r.motion.steps.back().trajectory.position.back() - home).norm() < 1e-9);
}

TEST_CASE("Push motion: down, straight push over length + gap, up, home, and the future grasp is checked", "[control]") {
  const Kinematics kin;
  const WorldSpec world = DefaultWorldSpec();
  const MotionConfig cfg;
  const JointVector home = HomeJoints(world);
  PushTarget p;
  p.X_BG_start = TopDown(Eigen::Vector3d(0.50, -0.10, 0.02), 0.0);
  p.direction_B = Eigen::Vector3d(0, 1, 0);
  p.push_length_m = 0.10;
  GraspTarget fg;
  fg.X_BG = TopDown(Eigen::Vector3d(0.50, 0.03, 0.03), 0.0);
  p.future_grasp = fg;
  const MotionResult r = PlanPush(kin, world, p, home, cfg);
  INFO(r.reason);
  REQUIRE(r.ok());
  CheckMotion(kin, r.motion, home, cfg);
  std::vector<std::string> names;
  for (const auto& s : r.motion.steps) names.push_back(s.segment);
  CHECK(names == std::vector<std::string>{"close", "above_start", "descend", "push", "retreat", "home"});
  const JointTrajectory& push = r.motion.steps[3].trajectory;
  const Eigen::Vector3d a = kin.Tcp(push.position.front()).translation(), b = kin.Tcp(push.position.back()).translation();
  CHECK((b - a - Eigen::Vector3d(0, 0.13, 0)).norm() < 1e-4);
  CHECK(push.duration_s() >= 0.13 / 0.05);
  for (std::size_t i = 1; i < push.size(); ++i) {
    CHECK((kin.Tcp(push.position[i]).translation() - kin.Tcp(push.position[i - 1]).translation()).norm() <= 0.0100001);
  }
  // The same push with the object's future grasp out of reach is infeasible, with the reason.
  fg.X_BG = TopDown(Eigen::Vector3d(1.5, 0.0, 0.03), 0.0);
  p.future_grasp = fg;
  const MotionResult f = PlanPush(kin, world, p, home, cfg);
  CHECK(f.status == MotionStatus::kIkFailure);
  CHECK(f.segment == "future_pregrasp");
  CHECK(f.motion.steps.empty());
}

TEST_CASE("An unreachable grasp reports infeasibility with its reason", "[control]") {
  const Kinematics kin;
  const WorldSpec world = DefaultWorldSpec();
  const JointVector home = HomeJoints(world);
  GraspTarget g;
  g.X_BG = TopDown(Eigen::Vector3d(1.3, 0.0, 0.03), 0.0);  // beyond the arm's reach
  const MotionResult r = PlanGrasp(kin, world, g, home);
  CHECK(r.status == MotionStatus::kIkFailure);
  CHECK(r.segment == "grasp");
  CHECK(r.reason.find("no IK solution") != std::string::npos);
  CHECK(r.motion.steps.empty());
  // A push whose path leaves the workspace fails in the push segment's end pose.
  PushTarget p;
  p.X_BG_start = TopDown(Eigen::Vector3d(0.6, 0.0, 0.02), 0.0);
  p.direction_B = Eigen::Vector3d(1, 0, 0);
  p.push_length_m = 0.6;
  const MotionResult pr = PlanPush(kin, world, p, home);
  CHECK_FALSE(pr.ok());
  CHECK(pr.segment == "push_end");
  CHECK_THROWS_AS(PlanPush(kin, world, PushTarget{p.X_BG_start, Eigen::Vector3d::Zero(), 0.1, 0.03, {}}, home),
                  BadInput);
}

TEST_CASE("A pose reachable only beyond a joint limit reports the joint limit", "[control]") {
  // The real WAM with J1 confined to [0.5, 0.6] rad: a grasp at azimuth -1 rad is out of that range
  // (reachable with J1 free), so the oracle must say "joint_limit", not "ik_failure".
  std::string urdf = ReadTextFile(DataPath("models/wam.urdf"));
  const std::string j1 = "<limit lower=\"-2.6\" upper=\"2.6\"";
  const std::size_t at = urdf.find(j1);
  REQUIRE(at != std::string::npos);
  urdf.replace(at, j1.size(), "<limit lower=\"0.5\" upper=\"0.6\"");
  const Kinematics narrow = Kinematics::FromUrdfText(urdf, DefaultGripperDimensions().tcp_from_mount_m, 0.0);
  const WorldSpec world = DefaultWorldSpec();
  JointVector q0 = HomeJoints(world);
  q0[0] = 0.55;
  GraspTarget g;
  g.X_BG = TopDown(Eigen::Vector3d(0.5 * std::cos(-1.0), 0.5 * std::sin(-1.0), 0.03), 0.0);
  MotionConfig cfg;
  cfg.ik.max_attempts = 50;
  const MotionResult r = PlanGrasp(narrow, world, g, q0, cfg);
  CHECK(r.status == MotionStatus::kJointLimit);
  CHECK(r.segment == "grasp");
  // The full-range arm reaches it.
  CHECK(PlanGrasp(Kinematics(), world, g, HomeJoints(world), cfg).ok());
}

TEST_CASE("MotionConfig loads from JSON and names the bad field", "[control]") {
  const auto j = ParseJson(R"({"cartesian_speed_m_per_s": 0.04, "ik": {"max_attempts": 10}})", "m.json");
  const MotionConfig c = ConfigFromJson<MotionConfig>(j, "m.json");
  CHECK(c.cartesian_speed_m_per_s == 0.04);
  CHECK(c.ik.max_attempts == 10);
  CHECK(c.lift_height_m == 0.30);
  const auto bad = ParseJson(R"({"lift_height_m": -1})", "m.json");
  try {
    ConfigFromJson<MotionConfig>(bad, "m.json");
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()).find("lift_height_m") != std::string::npos);
  }
  const auto typo = ParseJson(R"({"lift_hieght_m": 0.2})", "m.json");
  CHECK_THROWS_AS(ConfigFromJson<MotionConfig>(typo, "m.json"), BadInput);
}
