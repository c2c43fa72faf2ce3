#include <catch2/catch.hpp>

#include <cmath>

#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/rng.h"
#include "control/ik.h"
#include "control/kinematics.h"

using namespace declutter;
using namespace declutter::control;

namespace {

JointVector RandomWithin(const JointLimits& lim, Rng* rng) {
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) q[i] = rng->Uniform(lim.lower_rad[i], lim.upper_rad[i]);
  return q;
}

// Barrett's DH table (docs/facts/wam.md §1.1, d7 = 0.06), an independent model of the same arm.
Eigen::Isometry3d DhTool(const JointVector& q) {
  const double a[7] = {0, 0, 0.045, -0.045, 0, 0, 0};
  const double alpha[7] = {-M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, 0};
  const double d[7] = {0, 0, 0.55, 0, 0.30, 0, 0.06};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, 0.346);
  for (int i = 0; i < 7; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.rotate(Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()));
    T.translate(Eigen::Vector3d(a[i], 0, d[i]));
    T.rotate(Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX()));
    X = X * T;
  }
  return X;
}

}  // namespace

TEST_CASE("Kinematics reads the WAM chain and the TCP offset", "[control]") {
  const Kinematics kin;
  CHECK(kin.joint_names()[0] == "wam_j1");
  CHECK(kin.joint_names()[6] == "wam_j7");
  CHECK(kin.frame_names()[1] == "shoulder_yaw_link");
  CHECK(kin.frame_names()[7] == "wrist_palm_link");
  CHECK(kin.frame_names()[8] == "tool_plate");
  CHECK(kin.tcp_from_mount_m() == DefaultGripperDimensions().tcp_from_mount_m);
  // q = 0: the arm points straight up, tool plate 1.256 m above the mount (docs/facts/wam.md §1.1).
  const Eigen::Isometry3d X_tool = kin.ToolPlate(JointVector::Zero());
  CHECK(X_tool.translation().isApprox(Eigen::Vector3d(0, 0, 1.256), 1e-12));
  CHECK(kin.Tcp(JointVector::Zero()).translation().z() == Approx(1.256 + kin.tcp_from_mount_m()));
  CHECK(kin.urdf_limits().lower_rad[3] == Approx(-0.9));
  CHECK(kin.limits().lower_rad[3] == Approx(-0.9 + 0.02));
  CHECK(kin.limits().upper_rad[4] == Approx(1.24 - 0.02));
}

TEST_CASE("Kinematics agrees with Barrett's DH table at random joint vectors", "[control]") {
  const Kinematics kin;
  Rng rng(11);
  for (int k = 0; k < 200; ++k) {
    const JointVector q = RandomWithin(kin.urdf_limits(), &rng);
    const Eigen::Isometry3d a = kin.ToolPlate(q), b = DhTool(q);
    REQUIRE((a.translation() - b.translation()).norm() < 1e-12);
    REQUIRE((a.linear() - b.linear()).norm() < 1e-12);
  }
}

TEST_CASE("TCP Jacobian matches finite differences", "[control]") {
  const Kinematics kin;
  Rng rng(12);
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const JointVector q = RandomWithin(kin.limits(), &rng);
    const Jacobian J = kin.TcpJacobian(q);
    const Eigen::Isometry3d X0 = kin.Tcp(q);
    for (int i = 0; i < kNumJoints; ++i) {
      JointVector qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Isometry3d Xp = kin.Tcp(qp), Xm = kin.Tcp(qm);
      const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
      // Angular velocity from the rotation change: R(q+h) R(q-h)^T ~ exp(2h [w]).
      const Eigen::AngleAxisd aa(Xp.linear() * Xm.linear().transpose());
      const Eigen::Vector3d w = aa.angle() * aa.axis() / (2 * h);
      REQUIRE((J.block<3, 1>(0, i) - v).norm() < 1e-6);
      REQUIRE((J.block<3, 1>(3, i) - w).norm() < 1e-6);
    }
    (void)X0;
  }
}

TEST_CASE("IK round trip from the mid-range seed at seeded random poses, within the limits", "[control]") {
  const Kinematics kin;
  Rng rng(13);
  IkConfig cfg;  // deterministic: no time-out
  int solved = 0;
  const int n = 500;
  for (int k = 0; k < n; ++k) {
    const JointVector q = RandomWithin(kin.limits(), &rng);
    const Eigen::Isometry3d X = kin.Tcp(q);
    const IkResult r = SolveIk(kin, X, kin.limits().Middle(), cfg);
    REQUIRE(kin.limits().Contains(r.q));
    if (!r.solved()) continue;
    ++solved;
    const Eigen::Matrix<double, 6, 1> e = PoseError(kin.Tcp(r.q), X);
    REQUIRE(e.head<3>().norm() <= cfg.position_tolerance_m);
    REQUIRE(e.tail<3>().norm() <= cfg.orientation_tolerance_rad);
  }
  CHECK(solved >= n * 995 / 1000);
}

TEST_CASE("IK from a nearby seed returns the nearby solution", "[control]") {
  const Kinematics kin;
  Rng rng(14);
  IkConfig cfg;
  cfg.seed_only = true;
  for (int k = 0; k < 200; ++k) {
    const JointVector q = RandomWithin(kin.limits(), &rng);
    JointVector seed = q;
    for (int i = 0; i < kNumJoints; ++i) seed[i] += rng.Uniform(-0.02, 0.02);
    seed = kin.limits().Clamp(seed);
    const IkResult r = SolveIk(kin, kin.Tcp(q), seed, cfg);
    REQUIRE(r.solved());
    // A redundant arm has a continuum of solutions; the seeded one stays within the seed's neighbourhood.
    CHECK((r.q - seed).cwiseAbs().maxCoeff() < 0.1);
  }
}

TEST_CASE("IK reports an unreachable pose and stays within the limits", "[control]") {
  const Kinematics kin;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1.6, 0.0, 0.0);  // beyond the arm's 0.86 m + gripper reach
  IkConfig cfg;
  cfg.max_attempts = 20;
  const IkResult r = SolveIk(kin, X, kin.limits().Middle(), cfg);
  CHECK_FALSE(r.solved());
  CHECK(r.status == IkStatus::kNotConverged);
  CHECK(r.attempts == 20);
  CHECK(kin.limits().Contains(r.q));
  CHECK(r.position_error_m > 0.3);
}

TEST_CASE("Kinematics rejects a URDF without the chain", "[control]") {
  CHECK_THROWS_AS(Kinematics::FromUrdfText("<robot name='x'><link name='base_link'/></robot>", 0.1, 0.02), BadInput);
  CHECK_THROWS_AS(Kinematics::FromUrdfText("not xml", 0.1, 0.02), BadInput);
  IkConfig bad;
  bad.max_iterations = 0;
  CHECK_THROWS_AS(ValidateConfig(bad, "IkConfig"), BadInput);
}
