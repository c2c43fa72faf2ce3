// RosBackend end to end against `declutter sim-bridge` (the simulated world behind the same ROS
// interface as the real robot), over this test process's rosmaster on loopback.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "common/paths.h"
#include "control/time_parameterization.h"
#include "control/ros/ros_backend.h"
#include "ros_test_util.h"

using namespace declutter;
using control::JointVector;

namespace {

using test::BridgeProcess;

control::RosBackendConfig BridgeConfig() {
  control::RosBackendConfig c = test::TestConfig();
  c.connect_timeout_s = 30.0;  // the bridge compiles the world and starts OSMesa first
  c.sense_timeout_s = 10.0;
  return c;
}

JointVector Away(const control::RosBackendConfig& c) {
  JointVector q = c.home_q();
  q(0) += 0.5;
  q(1) += 0.6;
  q(3) -= 0.7;
  return q;
}

}  // namespace

TEST_CASE("Through sim-bridge: a trajectory reaches its goal, the gripper moves, sense sees the table") {
  const control::RosBackendConfig c = BridgeConfig();
  BridgeProcess bridge(DataPath("scenes/isolated_box.json"));
  control::RosBackend backend(c);
  const JointVector q0 = backend.joints();
  CHECK((q0 - c.home_q()).cwiseAbs().maxCoeff() < 0.05);

  const control::ExecutionReport r = backend.execute(control::MinimumJerkMove(q0, Away(c), 0.8, 4.0));
  INFO(r.message);
  CHECK(r.reached);
  CHECK((backend.joints() - Away(c)).cwiseAbs().maxCoeff() <= c.goal_tolerance_rad);
  CHECK(r.max_tracking_error_rad < c.path_tolerance_rad);

  const control::GripperReport closed = backend.gripper(control::GripperCommand::kClose);
  INFO(closed.message);
  CHECK(closed.message.empty());
  // Closed on nothing: at (MuJoCo's soft slide limits let the pressing fingers pass it by a few mm)
  // or below the closed gap.
  CHECK(closed.opening_m < 0.03 + c.gripper_holding_margin_m);
  CHECK(closed.opening_m > 0.01);
  CHECK_FALSE(closed.holding);
  const control::GripperReport open = backend.gripper(control::GripperCommand::kOpen);
  CHECK(open.message.empty());
  CHECK(open.opening_m == Approx(0.07).margin(0.003));

  const control::ExecutionReport h = backend.home();
  INFO(h.message);
  REQUIRE(h.reached);
  const perception::DepthFrame f = backend.sense();
  std::vector<float> valid;
  for (float z : f.depth_m)
    if (std::isfinite(z)) valid.push_back(z);
  CHECK(valid.size() > f.size() / 2);
  REQUIRE(!valid.empty());
  std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
  CHECK(valid[valid.size() / 2] == Approx(1.10).margin(0.03));  // the table top, 1.10 m below the camera
  CHECK(f.X_BC.isApprox(c.X_BC()));
  CHECK(f.rgb.size() == 3 * f.size());
}

TEST_CASE("Through sim-bridge: RosBackend stops when the bridge stops publishing joint states") {
  const control::RosBackendConfig c = BridgeConfig();
  BridgeProcess bridge(DataPath("scenes/isolated_box.json"));
  control::RosBackend backend(c);
  const JointVector q0 = backend.joints();
  const control::JointTrajectory t = control::MinimumJerkMove(q0, Away(c), 0.4, 4.0);
  std::thread freezer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    ::kill(bridge.pid(), SIGSTOP);  // the driver hangs: no more joint states
  });
  const control::ExecutionReport r = backend.execute(t);
  freezer.join();
  CHECK_FALSE(r.reached);
  CHECK_THAT(r.message, Catch::Contains("joint states stopped arriving") && Catch::Contains("hold"));
  ::kill(bridge.pid(), SIGCONT);
  // The bridge takes the hold it missed while stopped: the arm stays short of the goal.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const JointVector q = backend.joints();
  CHECK((q - Away(c)).cwiseAbs().maxCoeff() > 0.2);
  CHECK((q - q0).cwiseAbs().maxCoeff() > 0.01);
}
