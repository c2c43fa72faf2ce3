#pragma once
// Test fixtures for tests/ros/: a rosmaster of this test process on a free loopback port, and a
// test-side robot driver (joint states, command capture, optional depth clouds) on the other side of
// the topics. The driver stands in for the robot, not for RosBackend, which is what these tests test.

#include <signal.h>
#include <unistd.h>

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/error.h"
#include "control/ros/ros_config.h"
#include "control/ros/ros_messages.h"
#include "control/ros/ros_node.h"
#include "control/ros/trajectory_checks.h"

namespace declutter::test {

/// This test process's rosmaster (`rosmaster --core -p PORT` on loopback) and ROS node. Started on
/// first use; every wait is bounded; the master is killed when the process exits, and its scratch
/// directory (logs, episodes) removed unless $DECLUTTER_KEEP_ROS_TEST_DIR is set.
class TestMaster {
 public:
  static TestMaster& Get() {
    static TestMaster* master = [] {
      auto* m = new TestMaster();
      std::atexit([] {
        if (ros::isStarted()) ros::shutdown();
        Get().Stop();
        std::error_code ignored;
        if (!std::getenv("DECLUTTER_KEEP_ROS_TEST_DIR")) std::filesystem::remove_all(Get().dir(), ignored);
      });
      return m;
    }();
    return *master;
  }

  const std::string& uri() const { return uri_; }
  const std::string& dir() const { return dir_; }

  /// Kills the master at once (SIGKILL): "the master goes away".
  void Kill() { master_->Kill(); }
  /// Starts the master again on the same port (after Kill) and waits for it.
  void Restart() {
    master_->Restart();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!control::RosMasterAlive()) {
      if (std::chrono::steady_clock::now() > deadline) throw Error("rosmaster did not come back at " + uri_);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

 private:
  TestMaster() {
    char tmpl[] = "/tmp/declutter-ros-test-XXXXXX";
    DECLUTTER_DEMAND(::mkdtemp(tmpl) != nullptr);
    dir_ = tmpl;
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::unsetenv("ROS_HOSTNAME");
    master_ = std::make_unique<control::LocalRosMaster>(DECLUTTER_ROSMASTER, dir_);
    uri_ = master_->uri();
    ::setenv("ROS_MASTER_URI", uri_.c_str(), 1);
    control::EnsureRosNode(uri_, "declutter_test", 20.0);
  }
  void Stop() { master_.reset(); }

  std::string dir_;
  std::string uri_;
  std::unique_ptr<control::LocalRosMaster> master_;
};

/// The test-side robot: publishes /joint_states at `rate_hz` from its own thread and records every
/// command. Modes: kFollow (joints follow the commanded trajectory exactly, from its receipt),
/// kFrozen (joints never move), kSilent (nothing is published). Gripper joints move to their
/// commanded positions at 0.1 m/s (stopping at `gripper_stop_position`, an object between the
/// fingers, when set >= 0).
class TestDriver {
 public:
  enum class Mode { kFollow, kFrozen, kSilent };

  TestDriver(const control::RosBackendConfig& config, const control::JointVector& q0, double rate_hz = 200.0)
      : config_(config), q_(q0), rate_hz_(rate_hz) {
    gripper_.assign(config.gripper_joint_names.size(), config.gripper_open_positions[0]);
    nh_.setCallbackQueue(&queue_);
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>(config.joint_states_topic, 50);
    // Like a camera driver: CameraInfo names the cloud's frame (RosBackend checks it at start).
    start_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>(config.camera_info_topic, 1, /*latch=*/true);
    start_info_pub_.publish(control::CameraInfoMsg(perception::CameraIntrinsics(), config.camera_frame, ros::Time::now()));
    arm_sub_ = nh_.subscribe<trajectory_msgs::JointTrajectory>(config.arm_command_topic, 10, &TestDriver::OnArm, this);
    grip_sub_ = nh_.subscribe<trajectory_msgs::JointTrajectory>(config.gripper_command_topic, 10, &TestDriver::OnGripper,
                                                                this);
    spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
    spinner_->start();
    thread_ = std::thread([this] { Loop(); });
  }
  ~TestDriver() {
    stop_ = true;
    thread_.join();
    spinner_->stop();
  }

  void SetMode(Mode mode) { mode_ = mode; }
  /// Switches to `mode` this long after the next arm command arrives.
  void SetModeAfterCommand(Mode mode, double delay_s) {
    std::lock_guard<std::mutex> lock(mu_);
    pending_mode_ = mode;
    pending_delay_s_ = delay_s;
    pending_ = true;
  }
  void SetGripperStop(double position) { gripper_stop_ = position; }
  /// Publishes this cloud (re-stamped with the current time) at 10 Hz.
  void PublishCloud(const perception::DepthFrame& frame) {
    std::lock_guard<std::mutex> lock(mu_);
    cloud_frame_ = frame;
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>(config_.points_topic, 1);
  }

  /// Publishes this frame as a 32FC1 depth image plus CameraInfo (re-stamped) at 10 Hz.
  void PublishDepthImage(const perception::DepthFrame& frame) {
    std::lock_guard<std::mutex> lock(mu_);
    image_frame_ = frame;
    image_pub_ = nh_.advertise<sensor_msgs::Image>(config_.depth_image_topic, 1);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>(config_.camera_info_topic, 1);
  }

  std::vector<trajectory_msgs::JointTrajectory> arm_commands() {
    std::lock_guard<std::mutex> lock(mu_);
    return arm_commands_;
  }
  std::vector<trajectory_msgs::JointTrajectory> gripper_commands() {
    std::lock_guard<std::mutex> lock(mu_);
    return gripper_commands_;
  }
  control::JointVector q() {
    std::lock_guard<std::mutex> lock(mu_);
    return q_;
  }

 private:
  void OnArm(const trajectory_msgs::JointTrajectoryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mu_);
    arm_commands_.push_back(*msg);
    trajectory_ = control::FromTrajectoryMsg(*msg, config_.joint_names, "test driver");
    started_ = std::chrono::steady_clock::now();
    if (pending_) {
      pending_ = false;
      switch_at_ = started_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(pending_delay_s_));
      switch_to_ = pending_mode_;
      switch_armed_ = true;
    }
  }
  void OnGripper(const trajectory_msgs::JointTrajectoryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mu_);
    gripper_commands_.push_back(*msg);
    if (!msg->points.empty()) gripper_target_ = msg->points.back().positions;
  }
  void Loop() {
    const auto period = std::chrono::duration<double>(1.0 / rate_hz_);
    auto next = std::chrono::steady_clock::now();
    auto last_cloud = next, last_image = next;
    while (!stop_) {
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
      sensor_msgs::JointState js;
      sensor_msgs::PointCloud2 cloud;
      sensor_msgs::Image image;
      sensor_msgs::CameraInfo info;
      bool send_cloud = false, send_image = false;
      {
        std::lock_guard<std::mutex> lock(mu_);
        const auto now = std::chrono::steady_clock::now();
        if (switch_armed_ && now >= switch_at_) {
          mode_ = switch_to_;
          switch_armed_ = false;
        }
        if (mode_ == Mode::kFollow && !trajectory_.empty())
          control::SampleTrajectory(trajectory_, std::chrono::duration<double>(now - started_).count(), &q_, nullptr);
        const double step = 0.1 / rate_hz_;
        for (std::size_t i = 0; i < gripper_.size() && i < gripper_target_.size(); ++i) {
          double target = gripper_target_[i];
          if (gripper_stop_ >= 0.0 && target < gripper_stop_) target = gripper_stop_;
          gripper_[i] += std::clamp(target - gripper_[i], -step, step);
        }
        js.header.stamp = ros::Time::now();
        js.name = config_.joint_names;
        js.position.assign(q_.data(), q_.data() + control::kNumJoints);
        for (std::size_t i = 0; i < gripper_.size(); ++i) {
          js.name.push_back(config_.gripper_joint_names[i]);
          js.position.push_back(gripper_[i]);
        }
        if (cloud_pub_ && now - last_cloud > std::chrono::milliseconds(100)) {
          last_cloud = now;
          perception::DepthFrame f = cloud_frame_;
          f.timestamp_s = ros::Time::now().toSec();
          cloud = control::CloudFromDepthFrame(f, "camera_rgb_optical_frame");
          send_cloud = true;
        }
        if (image_pub_ && now - last_image > std::chrono::milliseconds(100)) {
          last_image = now;
          const auto& k = image_frame_.intrinsics;
          image.header.stamp = info.header.stamp = ros::Time::now();
          image.header.frame_id = info.header.frame_id = config_.camera_frame;
          image.width = info.width = k.width;
          image.height = info.height = k.height;
          image.encoding = "32FC1";
          image.step = 4 * k.width;
          image.data.resize(4 * image_frame_.depth_m.size());
          std::memcpy(image.data.data(), image_frame_.depth_m.data(), image.data.size());
          info.K = {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0};
          send_image = true;
        }
      }
      if (mode_ != Mode::kSilent) joint_pub_.publish(js);
      if (send_cloud) cloud_pub_.publish(cloud);
      if (send_image) {
        info_pub_.publish(info);
        image_pub_.publish(image);
      }
    }
  }

  control::RosBackendConfig config_;
  ros::NodeHandle nh_;
  ros::CallbackQueue queue_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  ros::Publisher joint_pub_, cloud_pub_, image_pub_, info_pub_, start_info_pub_;
  ros::Subscriber arm_sub_, grip_sub_;
  std::mutex mu_;
  control::JointVector q_;
  std::vector<double> gripper_, gripper_target_;
  double gripper_stop_ = -1.0;
  control::JointTrajectory trajectory_;
  std::chrono::steady_clock::time_point started_, switch_at_;
  bool pending_ = false, switch_armed_ = false;
  Mode pending_mode_ = Mode::kFollow, switch_to_ = Mode::kFollow;
  double pending_delay_s_ = 0.0;
  std::atomic<Mode> mode_{Mode::kFollow};
  std::vector<trajectory_msgs::JointTrajectory> arm_commands_, gripper_commands_;
  perception::DepthFrame cloud_frame_, image_frame_;
  double rate_hz_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// `declutter sim-bridge --scene SCENE --master (this process's master) EXTRA...` as a child process
/// for one test (log: sim_bridge.log in the master's directory); SIGCONT + SIGTERM and a bounded reap
/// at the end.
class BridgeProcess {
 public:
  explicit BridgeProcess(const std::string& scene_path, const std::vector<std::string>& extra = {"--seed", "3"}) {
    const TestMaster& master = TestMaster::Get();
    std::vector<std::string> argv = {std::string(DECLUTTER_BINARY_DIR) + "/declutter", "sim-bridge", "--scene", scene_path,
                                     "--master", master.uri(), "--duration-s", "120"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    pid_ = control::SpawnProcess(argv, master.dir() + "/sim_bridge.log");
  }
  ~BridgeProcess() {
    ::kill(pid_, SIGCONT);
    ::kill(pid_, SIGTERM);
    control::ReapProcess(pid_, 10.0);
  }
  BridgeProcess(const BridgeProcess&) = delete;
  BridgeProcess& operator=(const BridgeProcess&) = delete;
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = 0;
};

/// Collects messages of type M on `topic` from its own queue and spinner.
template <class M>
class Collector {
 public:
  explicit Collector(const std::string& topic) {
    nh_.setCallbackQueue(&queue_);
    sub_ = nh_.subscribe<M>(topic, 1000, boost::function<void(const boost::shared_ptr<const M>&)>(
                                             [this](const boost::shared_ptr<const M>& m) {
                                               std::lock_guard<std::mutex> lock(mu_);
                                               msgs_.push_back(*m);
                                             }));
    spinner_.start();
  }
  ~Collector() { spinner_.stop(); }
  std::vector<M> msgs() {
    std::lock_guard<std::mutex> lock(mu_);
    return msgs_;
  }
  /// Waits at most `timeout_s` for at least `n` messages.
  bool WaitFor(std::size_t n, double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < deadline) {
      if (msgs().size() >= n) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return msgs().size() >= n;
  }

 private:
  ros::NodeHandle nh_;
  ros::CallbackQueue queue_;
  ros::AsyncSpinner spinner_{1, &queue_};
  ros::Subscriber sub_;
  std::mutex mu_;
  std::vector<M> msgs_;
};


/// A configuration for tests: the defaults with short time-outs and this process's master.
inline control::RosBackendConfig TestConfig() {
  control::RosBackendConfig c;
  c.master_uri = TestMaster::Get().uri();
  c.node_name = "declutter_test";
  c.connect_timeout_s = 3.0;
  c.joint_state_timeout_s = 0.3;
  c.goal_time_tolerance_s = 1.0;
  c.sense_timeout_s = 3.0;
  // The test driver publishes no tf and no CameraInfo: the typed-in pose (tests of tf use the bridge).
  c.camera_pose_source = control::RosCameraPoseSource::kConfig;
  return c;
}

}  // namespace declutter::test
