// The safety checks RosBackend applies before sending a trajectory, and the reference it tracks.

#include <catch2/catch.hpp>

#include "common/rng.h"
#include "control/time_parameterization.h"
#include "control/ros/trajectory_checks.h"

using namespace declutter;
using control::JointTrajectory;
using control::JointVector;

namespace {
JointVector Home() { return control::RosBackendConfig().home_q(); }
}  // namespace

TEST_CASE("CheckTrajectory accepts a rest-to-rest move within the limits") {
  const control::RosBackendConfig c;
  JointVector q1 = Home();
  q1(0) = 1.0;
  q1(3) = 1.5;
  const JointTrajectory t = control::MinimumJerkMove(Home(), q1, 1.0, 4.0);
  CHECK(control::CheckTrajectory(t, c, Home()).empty());
}

TEST_CASE("CheckTrajectory refuses over-speed, out-of-limit, badly timed and misplaced trajectories") {
  const control::RosBackendConfig c;
  JointVector q1 = Home();
  q1(1) += 1.0;
  JointTrajectory fast;
  fast.time_s = {0.0, 0.4};
  fast.position = {Home(), q1};
  fast.velocity = {JointVector::Zero(), JointVector::Zero()};
  CHECK_THAT(control::CheckTrajectory(fast, c, Home()), Catch::Contains("joint 2") && Catch::Contains("velocity limit"));

  JointTrajectory sample_speed = control::MinimumJerkMove(Home(), q1, 0.5, 4.0);
  sample_speed.velocity[1](4) = 2.5;
  CHECK_THAT(control::CheckTrajectory(sample_speed, c, Home()),
             Catch::Contains("sample 1, joint 5") && Catch::Contains("velocity 2.5"));

  JointVector q_bad = Home();
  q_bad(3) = 3.2;  // J4 upper limit 3.1
  CHECK_THAT(control::CheckTrajectory(control::MinimumJerkMove(Home(), q_bad, 0.5, 4.0), c, Home()),
             Catch::Contains("joint 4") && Catch::Contains("outside the joint limits"));

  control::RosBackendConfig margin = c;
  margin.joint_limit_margin_rad = 0.1;
  JointVector q_near = Home();
  q_near(3) = 3.05;  // inside the limit, inside the margin
  CHECK(control::CheckTrajectory(control::MinimumJerkMove(Home(), q_near, 0.5, 4.0), c, Home()).empty());
  CHECK_THAT(control::CheckTrajectory(control::MinimumJerkMove(Home(), q_near, 0.5, 4.0), margin, Home()),
             Catch::Contains("outside the joint limits"));

  JointTrajectory backwards = control::MinimumJerkMove(Home(), q1, 0.5, 4.0);
  backwards.time_s[1] = backwards.time_s[0];
  CHECK_THAT(control::CheckTrajectory(backwards, c, Home()), Catch::Contains("does not increase"));
  CHECK_THAT(control::CheckTrajectory(JointTrajectory{}, c, Home()), Catch::Contains("empty"));

  JointVector elsewhere = Home();
  elsewhere(6) += 0.3;
  CHECK_THAT(control::CheckTrajectory(control::MinimumJerkMove(Home(), q1, 0.5, 4.0), c, elsewhere),
             Catch::Contains("joint 7") && Catch::Contains("start_tolerance_rad"));
}

TEST_CASE("SampleTrajectory passes through the samples and its velocity is the derivative of its position") {
  Rng rng(9);
  JointTrajectory t;
  for (int k = 0; k < 5; ++k) {
    t.time_s.push_back(0.3 * k + (k > 0 ? 0.1 * rng.Uniform(0.0, 1.0) : 0.0));
    JointVector q, v;
    for (int j = 0; j < control::kNumJoints; ++j) {
      q(j) = rng.Uniform(-1.0, 1.0);
      v(j) = rng.Uniform(-0.5, 0.5);
    }
    t.position.push_back(q);
    t.velocity.push_back(v);
  }
  for (std::size_t k = 0; k < t.size(); ++k) {
    JointVector q, qd;
    control::SampleTrajectory(t, t.time_s[k], &q, &qd);
    CHECK((q - t.position[k]).norm() < 1e-12);
    CHECK((qd - t.velocity[k]).norm() < 1e-9);
  }
  const double h = 1e-6;
  for (double s = 0.05; s < t.duration_s(); s += 0.07) {
    JointVector a, b, qd;
    control::SampleTrajectory(t, s - h, &a, nullptr);
    control::SampleTrajectory(t, s + h, &b, nullptr);
    control::SampleTrajectory(t, s, nullptr, &qd);
    CHECK(((b - a) / (2 * h) - qd).norm() < 1e-5);
  }
  // Rest-to-rest: peak speed as asked (the samples' cubic interpolation of the quintic, to 0.1%).
  JointVector q1 = JointVector::Zero();
  q1(2) = 1.2;
  const JointTrajectory move = control::MinimumJerkMove(JointVector::Zero(), q1, 0.6, 4.0);
  JointVector qd_mid;
  control::SampleTrajectory(move, 0.5 * move.duration_s(), nullptr, &qd_mid);
  CHECK(qd_mid(2) == Approx(0.6).epsilon(1e-3));
}
