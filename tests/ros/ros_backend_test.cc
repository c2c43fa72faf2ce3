// RosBackend against a test-side driver over a real rosmaster on loopback (started by the fixture):
// the safety behaviour of issue 9. Every wait is bounded by the configuration's time-outs.

#include <catch2/catch.hpp>

#include "control/time_parameterization.h"
#include "control/ros/ros_backend.h"
#include "ros_test_util.h"

using namespace declutter;
using control::JointVector;
using test::TestDriver;

namespace {

JointVector Away(const control::RosBackendConfig& c) {
  JointVector q = c.home_q();
  q(0) += 0.6;
  q(1) += 0.5;
  q(3) -= 0.8;
  return q;
}

}  // namespace

TEST_CASE("RosBackend executes a trajectory to its goal and goes home") {
  const control::RosBackendConfig c = test::TestConfig();
  TestDriver driver(c, c.home_q());
  control::RosBackend backend(c);
  CHECK((backend.joints() - c.home_q()).norm() < 1e-9);
  const control::JointTrajectory t = control::MinimumJerkMove(c.home_q(), Away(c), 1.5, 4.0);
  const control::ExecutionReport r = backend.execute(t);
  INFO(r.message);
  CHECK(r.reached);
  CHECK(r.message.empty());
  CHECK(r.duration_s >= t.duration_s());
  CHECK((backend.joints() - Away(c)).cwiseAbs().maxCoeff() <= c.goal_tolerance_rad);
  REQUIRE(driver.arm_commands().size() == 1);
  CHECK(driver.arm_commands()[0].points.size() == t.size());
  const control::ExecutionReport h = backend.home();
  CHECK(h.reached);
  CHECK((backend.joints() - c.home_q()).cwiseAbs().maxCoeff() <= c.goal_tolerance_rad);
  CHECK(driver.arm_commands().size() == 2);
  // Already home: nothing is sent.
  CHECK(backend.home().reached);
  CHECK(driver.arm_commands().size() == 2);
}

TEST_CASE("RosBackend refuses an over-speed trajectory and sends nothing") {
  const control::RosBackendConfig c = test::TestConfig();
  TestDriver driver(c, c.home_q());
  control::RosBackend backend(c);
  control::JointTrajectory t;  // 0.8 rad in 0.2 s on joint 4
  t.time_s = {0.0, 0.2};
  t.position = {c.home_q(), Away(c)};
  t.velocity = {control::JointVector::Zero(), control::JointVector::Zero()};
  const control::ExecutionReport r = backend.execute(t);
  CHECK_FALSE(r.reached);
  CHECK_THAT(r.message, Catch::StartsWith("refused:") && Catch::Contains("velocity limit"));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK(driver.arm_commands().empty());
  CHECK((backend.joints() - c.home_q()).norm() < 1e-9);
}

TEST_CASE("RosBackend refuses a trajectory outside the joint limits and sends nothing") {
  const control::RosBackendConfig c = test::TestConfig();
  TestDriver driver(c, c.home_q());
  control::RosBackend backend(c);
  JointVector q = c.home_q();
  q(5) = 1.7;  // J6 limit 1.6
  const control::ExecutionReport r = backend.execute(control::MinimumJerkMove(c.home_q(), q, 0.5, 4.0));
  CHECK_FALSE(r.reached);
  CHECK_THAT(r.message, Catch::StartsWith("refused:") && Catch::Contains("joint 6") && Catch::Contains("joint limits"));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK(driver.arm_commands().empty());
}

TEST_CASE("RosBackend stops with a hold when joint states stop arriving, and does not resend") {
  const control::RosBackendConfig c = test::TestConfig();
  TestDriver driver(c, c.home_q());
  control::RosBackend backend(c);
  driver.SetModeAfterCommand(TestDriver::Mode::kSilent, 0.4);
  const control::JointTrajectory t = control::MinimumJerkMove(c.home_q(), Away(c), 0.5, 4.0);  // ~2.4 s
  const auto start = std::chrono::steady_clock::now();
  const control::ExecutionReport r = backend.execute(t);
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK_FALSE(r.reached);
  CHECK_THAT(r.message, Catch::Contains("joint states stopped arriving") && Catch::Contains("hold"));
  CHECK(took_s < t.duration_s());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto commands = driver.arm_commands();
  REQUIRE(commands.size() == 2);  // the trajectory and the hold, nothing resent
  CHECK(commands[0].points.size() == t.size());
  REQUIRE(commands[1].points.size() == 1);
  // The hold is at the last measured position (where the driver stopped publishing).
  const JointVector q_stop = driver.q();
  for (int j = 0; j < control::kNumJoints; ++j) CHECK(commands[1].points[0].positions[j] == Approx(q_stop(j)).margin(0.05));
  CHECK((q_stop - c.home_q()).cwiseAbs().maxCoeff() > 0.01);  // it had moved
  CHECK_THROWS_WITH(backend.joints(), Catch::Contains("no joint states"));
}

TEST_CASE("RosBackend stops with a hold when the tracking error exceeds the bound") {
  const control::RosBackendConfig c = test::TestConfig();
  TestDriver driver(c, c.home_q());
  driver.SetMode(TestDriver::Mode::kFrozen);
  control::RosBackend backend(c);
  const control::ExecutionReport r = backend.execute(control::MinimumJerkMove(c.home_q(), Away(c), 1.0, 4.0));
  CHECK_FALSE(r.reached);
  CHECK_THAT(r.message, Catch::Contains("tracking error") && Catch::Contains("path_tolerance_rad"));
  CHECK(r.max_tracking_error_rad > c.path_tolerance_rad);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto commands = driver.arm_commands();
  REQUIRE(commands.size() == 2);
  CHECK(commands[1].points.size() == 1);
}

TEST_CASE("RosBackend stops with a hold when the goal is not reached in time after the trajectory's end") {
  control::RosBackendConfig c = test::TestConfig();
  c.path_tolerance_rad = 1.0;  // so that only the goal time-out can fire
  c.goal_time_tolerance_s = 0.3;
  TestDriver driver(c, c.home_q());
  driver.SetMode(TestDriver::Mode::kFrozen);
  control::RosBackend backend(c);
  JointVector q1 = c.home_q();
  q1(2) += 0.3;
  const control::JointTrajectory t = control::MinimumJerkMove(c.home_q(), q1, 1.0, 4.0);
  const control::ExecutionReport r = backend.execute(t);
  CHECK_FALSE(r.reached);
  CHECK_THAT(r.message, Catch::Contains("goal not reached") && Catch::Contains("hold"));
  CHECK(r.duration_s >= t.duration_s() + c.goal_time_tolerance_s);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK(driver.arm_commands().size() == 2);
}

TEST_CASE("RosBackend stops with a hold and throws when the ROS master goes away") {
  const control::RosBackendConfig c = test::TestConfig();
  {
    TestDriver driver(c, c.home_q());
    control::RosBackend backend(c);
    const control::JointTrajectory t = control::MinimumJerkMove(c.home_q(), Away(c), 0.5, 4.0);
    std::thread killer([] {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      test::TestMaster::Get().Kill();
    });
    const auto start = std::chrono::steady_clock::now();
    CHECK_THROWS_WITH(backend.execute(t), Catch::Contains("master") && Catch::Contains("hold"));
    const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    killer.join();
    CHECK(took_s < t.duration_s());
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto commands = driver.arm_commands();
    REQUIRE(commands.size() == 2);
    CHECK(commands[1].points.size() == 1);
    // The driver follows the hold: it stopped well short of the goal.
    CHECK((driver.q() - Away(c)).cwiseAbs().maxCoeff() > 0.1);
    // Broken from now on.
    CHECK_THROWS_WITH(backend.joints(), Catch::Contains("stopped"));
    CHECK_THROWS_WITH(backend.home(), Catch::Contains("stopped"));
  }
  test::TestMaster::Get().Restart();
}

TEST_CASE("RosBackend sends nothing more once the ROS master is gone") {
  const control::RosBackendConfig c = test::TestConfig();
  {
    TestDriver driver(c, c.home_q());
    control::RosBackend backend(c);
    JointVector q1 = c.home_q();
    q1(2) += 0.2;
    REQUIRE(backend.execute(control::MinimumJerkMove(c.home_q(), q1, 1.0, 4.0)).reached);  // connected and moving
    test::TestMaster::Get().Kill();
    CHECK_THROWS_WITH(backend.execute(control::MinimumJerkMove(q1, c.home_q(), 1.0, 4.0)),
                      Catch::Contains("master") && Catch::Contains("not sent"));
    CHECK_THROWS_WITH(backend.gripper(control::GripperCommand::kClose), Catch::Contains("stopped"));
    CHECK_THROWS_WITH(backend.sense(), Catch::Contains("stopped"));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    CHECK(driver.arm_commands().size() == 1);  // the joint states still arrive: only the master is gone
    CHECK(driver.gripper_commands().empty());
    CHECK((driver.q() - q1).cwiseAbs().maxCoeff() < 1e-9);
  }
  test::TestMaster::Get().Restart();
}

TEST_CASE("RosBackend gripper opens and closes, and reports holding when the fingers stop on an object") {
  const control::RosBackendConfig c = test::TestConfig();
  TestDriver driver(c, c.home_q());
  control::RosBackend backend(c);
  const control::GripperReport closed = backend.gripper(control::GripperCommand::kClose);
  INFO(closed.message);
  CHECK(closed.message.empty());
  CHECK(closed.opening_m == Approx(c.gripper_opening_offset_m).margin(1e-3));
  CHECK_FALSE(closed.holding);
  const control::GripperReport open = backend.gripper(control::GripperCommand::kOpen);
  CHECK(open.message.empty());
  CHECK(open.opening_m == Approx(0.07).margin(1e-3));
  driver.SetGripperStop(0.01);  // an object 0.05 m wide
  const control::GripperReport holding = backend.gripper(control::GripperCommand::kClose);
  CHECK(holding.holding);
  CHECK(holding.opening_m == Approx(0.05).margin(1e-3));
  CHECK(driver.gripper_commands().size() == 3);
}

TEST_CASE("RosBackend senses a frame stamped after the last motion, with the configured camera pose") {
  const control::RosBackendConfig c = test::TestConfig();
  TestDriver driver(c, c.home_q());
  perception::DepthFrame published;
  published.depth_m.assign(published.size(), 1.1f);
  published.depth_m[5] = NAN;
  driver.PublishCloud(published);
  control::RosBackend backend(c);
  const perception::DepthFrame f = backend.sense();
  CHECK(f.depth(10, 10) == Approx(1.1f));
  CHECK(std::isnan(f.depth_m[5]));
  CHECK(f.X_BC.isApprox(c.X_BC()));
  // Away from home: sense() brings the arm home first, and the frame is one taken after that.
  REQUIRE(backend.execute(control::MinimumJerkMove(c.home_q(), Away(c), 1.5, 4.0)).reached);
  const perception::DepthFrame g = backend.sense();
  const double after_s = ros::Time::now().toSec();
  CHECK((backend.joints() - c.home_q()).cwiseAbs().maxCoeff() <= c.goal_tolerance_rad);
  REQUIRE(driver.arm_commands().size() == 2);  // the move and the way home
  const double home_duration_s = driver.arm_commands()[1].points.back().time_from_start.toSec();
  CHECK(g.timestamp_s > after_s - 0.3);  // newer than the end of the way home (frames every 0.1 s)
  CHECK(home_duration_s > 1.0);
}

TEST_CASE("RosBackend senses from a depth image with its CameraInfo") {
  control::RosBackendConfig c = test::TestConfig();
  c.depth_source = control::RosDepthSource::kImage;
  TestDriver driver(c, c.home_q());
  perception::DepthFrame published;
  published.intrinsics.width = 320;
  published.intrinsics.height = 240;
  published.intrinsics.fx = published.intrinsics.fy = 287.9;
  published.intrinsics.cx = 159.5;
  published.intrinsics.cy = 119.5;
  published.depth_m.assign(published.size(), 0.9f);
  published.depth_m[7] = NAN;
  driver.PublishDepthImage(published);
  control::RosBackend backend(c);
  const perception::DepthFrame f = backend.sense();
  CHECK(f.intrinsics.width == 320);
  CHECK(f.intrinsics.fx == Approx(287.9));
  CHECK(f.intrinsics.cy == Approx(119.5));
  CHECK(f.depth(100, 100) == Approx(0.9f));
  CHECK(std::isnan(f.depth_m[7]));
  CHECK(f.X_BC.isApprox(c.X_BC()));
}

TEST_CASE("RosBackend refuses to start without joint states, naming the topic") {
  control::RosBackendConfig c = test::TestConfig();
  c.connect_timeout_s = 0.5;
  c.joint_states_topic = "/nobody_publishes_here";
  CHECK_THROWS_WITH(control::RosBackend(c), Catch::Contains("/nobody_publishes_here"));
}

TEST_CASE("RosBackend::sense: a malformed frame from the driver is a SensorFailure, no frame a BackendFailure") {
  control::RosBackendConfig c = test::TestConfig();
  c.depth_source = control::RosDepthSource::kImage;
  c.sense_timeout_s = 1.0;
  TestDriver driver(c, c.home_q());
  {
    control::RosBackend backend(c);
    // Nothing on the depth topics: the robot's side is broken, not the frame.
    CHECK_THROWS_AS(backend.sense(), control::BackendFailure);
  }
  // A driver that sends an image whose data is shorter than its rows say (a 320 x 240 CameraInfo,
  // 100 pixels of data): the frame is unusable, the episode's perception fails.
  perception::DepthFrame broken;
  broken.intrinsics.width = 320;
  broken.intrinsics.height = 240;
  broken.depth_m.assign(100, 0.9f);
  driver.PublishDepthImage(broken);
  control::RosBackend backend(c);
  try {
    backend.sense();
    FAIL("sense() accepted a malformed image");
  } catch (const control::SensorFailure& e) {
    CHECK(std::string(e.what()).find(c.depth_image_topic) != std::string::npos);
  }
}
