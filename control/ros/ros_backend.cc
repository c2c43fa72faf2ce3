#include "control/ros/ros_backend.h"

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "control/ros/ros_messages.h"
#include "control/ros/ros_node.h"
#include "control/ros/trajectory_checks.h"

namespace declutter::control {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
Clock::duration Seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

struct RosBackend::Impl {
  RosBackendConfig c;
  std::unique_ptr<ros::NodeHandle> nh;
  ros::CallbackQueue queue;
  std::unique_ptr<ros::AsyncSpinner> spinner;
  ros::Publisher arm_pub, gripper_pub;
  ros::Subscriber joint_sub;

  std::mutex mu;
  std::condition_variable cv;
  // Latest measurements (guarded by mu).
  bool have_arm = false;
  JointVector q = JointVector::Zero();
  Clock::time_point arm_received;
  std::uint64_t arm_count = 0;
  bool have_gripper = false;
  double opening_m = 0.0;
  Clock::time_point gripper_received;
  sensor_msgs::PointCloud2ConstPtr cloud;
  sensor_msgs::ImageConstPtr image;
  sensor_msgs::CameraInfoConstPtr info;
  ros::Time frame_after;  // frames must be stamped after this

  bool broken = false;
  std::string broken_reason;
  Clock::time_point last_master_check;

  void OnJointState(const sensor_msgs::JointStateConstPtr& msg) {
    std::vector<double> arm, grip;
    const bool got_arm = ExtractPositions(*msg, c.joint_names, &arm);
    const bool got_grip = ExtractPositions(*msg, c.gripper_joint_names, &grip);
    if (!got_arm && !got_grip) return;
    std::lock_guard<std::mutex> lock(mu);
    const Clock::time_point now = Clock::now();
    if (got_arm) {
      for (int j = 0; j < kNumJoints; ++j) q(j) = arm[j];
      have_arm = true;
      arm_received = now;
      ++arm_count;
    }
    if (got_grip) {
      double sum = 0.0;
      for (double p : grip) sum += p;
      opening_m = c.gripper_opening_offset_m + c.gripper_opening_per_unit_m * sum;
      have_gripper = true;
      gripper_received = now;
    }
    cv.notify_all();
  }

  void ThrowIfBroken() const {
    if (broken) throw BackendFailure("RosBackend is stopped: " + broken_reason);
  }

  /// Declares the connection broken after a stop; throws.
  [[noreturn]] void Break(const std::string& reason) {
    broken = true;
    broken_reason = reason;
    throw BackendFailure(reason);
  }

  /// Checks the master at most every master_check_period_s; false if it is gone.
  bool MasterOk(bool force = false) {
    if (!force && SecondsSince(last_master_check) < c.master_check_period_s) return true;
    last_master_check = Clock::now();
    return RosMasterAlive();
  }

  /// Fresh arm joints (received within joint_state_timeout_s), waiting at most connect_timeout_s.
  JointVector FreshJoints() {
    std::unique_lock<std::mutex> lock(mu);
    const Clock::time_point deadline = Clock::now() + Seconds(c.connect_timeout_s);
    while (!(have_arm && SecondsSince(arm_received) <= c.joint_state_timeout_s)) {
      if (cv.wait_until(lock, deadline) == std::cv_status::timeout &&
          !(have_arm && SecondsSince(arm_received) <= c.joint_state_timeout_s)) {
        throw BackendFailure("no joint states for the arm joints (" + c.joint_names[0] + ", ...) on " + c.joint_states_topic +
                    " within " + Num(c.connect_timeout_s) + " s");
      }
    }
    return q;
  }

  /// Waits (at most connect_timeout_s) until `pub` has a subscriber.
  bool WaitForSubscriber(const ros::Publisher& pub) {
    const Clock::time_point deadline = Clock::now() + Seconds(c.connect_timeout_s);
    while (pub.getNumSubscribers() == 0) {
      if (Clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  void SendHold(const JointVector& q_hold) {
    arm_pub.publish(HoldMsg(c.joint_names, std::vector<double>(q_hold.data(), q_hold.data() + kNumJoints), c.hold_time_s));
  }

  ExecutionReport Execute(const JointTrajectory& t) {
    ThrowIfBroken();
    ExecutionReport report;
    const JointVector q_now = FreshJoints();
    const std::string why = CheckTrajectory(t, c, q_now);
    if (!why.empty()) {
      report.message = "refused: " + why;
      return report;
    }
    if (!WaitForSubscriber(arm_pub)) {
      report.message = "refused: no controller subscribes to " + c.arm_command_topic + " (waited " +
                       Num(c.connect_timeout_s) + " s)";
      return report;
    }
    // A dropped master: nothing new starts (established connections would still carry it, but a
    // robot whose master is gone is not one to start moving), and every later call is refused.
    if (!MasterOk(/*force=*/true))
      Break("stopped: the ROS master at " + RosMasterUri() + " is gone; the trajectory was not sent");
    arm_pub.publish(ToTrajectoryMsg(t, c.joint_names));
    const Clock::time_point start = Clock::now();
    const double duration = t.duration_s();
    const Clock::time_point deadline = start + Seconds(duration + c.goal_time_tolerance_s);
    const JointVector& q_goal = t.position.back();
    std::uint64_t seen = 0;
    auto finish = [&](bool reached, const std::string& message) {
      report.reached = reached;
      report.message = message;
      report.duration_s = SecondsSince(start);
      std::lock_guard<std::mutex> lock(mu);
      frame_after = ros::Time::now();
      return report;
    };
    // Bounded: every pass waits at most 10 ms, and the loop ends at `deadline` at the latest.
    for (;;) {
      JointVector q_meas;
      double age_s;
      std::uint64_t count;
      {
        std::unique_lock<std::mutex> lock(mu);
        cv.wait_for(lock, std::chrono::milliseconds(10), [&] { return arm_count != seen; });
        q_meas = q;
        age_s = SecondsSince(arm_received);
        count = arm_count;
      }
      const double t_s = SecondsSince(start);
      if (age_s > c.joint_state_timeout_s) {
        SendHold(q_meas);
        return finish(false, "stopped: joint states stopped arriving on " + c.joint_states_topic + " (none for " +
                                 Num(age_s) + " s > joint_state_timeout_s " + Num(c.joint_state_timeout_s) +
                                 " s); sent a hold");
      }
      if (!MasterOk()) {
        SendHold(q_meas);
        finish(false, "");
        Break("stopped: the ROS master at " + RosMasterUri() + " went away during a trajectory; sent a hold");
      }
      if (count != seen) {
        seen = count;
        JointVector q_ref;
        SampleTrajectory(t, t_s, &q_ref, nullptr);
        Eigen::Index j = 0;
        const double err = (q_meas - q_ref).cwiseAbs().maxCoeff(&j);
        report.max_tracking_error_rad = std::max(report.max_tracking_error_rad, err);
        if (err > c.path_tolerance_rad) {
          SendHold(q_meas);
          return finish(false, "stopped: tracking error " + Num(err) + " rad on joint " + std::to_string(j + 1) + " (" +
                                   c.joint_names[j] + ") exceeds path_tolerance_rad " + Num(c.path_tolerance_rad) +
                                   " at t = " + Num(t_s) + " s; sent a hold");
        }
        if (t_s >= duration && (q_meas - q_goal).cwiseAbs().maxCoeff() <= c.goal_tolerance_rad) return finish(true, "");
      }
      if (Clock::now() >= deadline) {
        SendHold(q_meas);
        return finish(false, "stopped: goal not reached within goal_time_tolerance_s " + Num(c.goal_time_tolerance_s) +
                                 " s after the trajectory's end (error " +
                                 Num((q_meas - q_goal).cwiseAbs().maxCoeff()) + " rad); sent a hold");
      }
    }
  }
};

RosBackend::RosBackend(RosBackendConfig config) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  config.Validate();
  m.c = std::move(config);
  EnsureRosNode(m.c.master_uri, m.c.node_name, m.c.connect_timeout_s);
  m.nh = std::make_unique<ros::NodeHandle>();
  m.nh->setCallbackQueue(&m.queue);
  m.arm_pub = m.nh->advertise<trajectory_msgs::JointTrajectory>(m.c.arm_command_topic, 10);
  m.gripper_pub = m.nh->advertise<trajectory_msgs::JointTrajectory>(m.c.gripper_command_topic, 10);
  m.joint_sub = m.nh->subscribe<sensor_msgs::JointState>(m.c.joint_states_topic, 50, &Impl::OnJointState, &m,
                                                         ros::TransportHints().tcpNoDelay());
  m.spinner = std::make_unique<ros::AsyncSpinner>(1, &m.queue);
  m.spinner->start();
  m.last_master_check = Clock::now();
  m.frame_after = ros::Time::now();
  m.FreshJoints();
}

RosBackend::~RosBackend() {
  if (!impl_) return;
  impl_->spinner->stop();
  impl_->joint_sub.shutdown();
  impl_->arm_pub.shutdown();
  impl_->gripper_pub.shutdown();
}

const RosBackendConfig& RosBackend::config() const { return impl_->c; }

JointVector RosBackend::joints() {
  impl_->ThrowIfBroken();
  return impl_->FreshJoints();
}

double RosBackend::gripper_opening_m() {
  std::lock_guard<std::mutex> lock(impl_->mu);
  if (!impl_->have_gripper)
    throw BackendFailure("no joint states for the gripper joints (" + impl_->c.gripper_joint_names[0] + ", ...) on " +
                impl_->c.joint_states_topic);
  return impl_->opening_m;
}

ExecutionReport RosBackend::execute(const JointTrajectory& trajectory) { return impl_->Execute(trajectory); }

ExecutionReport RosBackend::home() {
  Impl& m = *impl_;
  m.ThrowIfBroken();
  const JointVector q_now = m.FreshJoints();
  const JointVector q_home = m.c.home_q();
  if ((q_now - q_home).cwiseAbs().maxCoeff() <= m.c.goal_tolerance_rad) {
    ExecutionReport report;
    report.reached = true;
    return report;
  }
  return m.Execute(RestToRestMove(q_now, q_home, m.c.home_speed_rad_per_s));
}

GripperReport RosBackend::gripper(GripperCommand command) {
  Impl& m = *impl_;
  m.ThrowIfBroken();
  GripperReport report;
  const bool close = command == GripperCommand::kClose;
  const std::vector<double>& target = close ? m.c.gripper_close_positions : m.c.gripper_open_positions;
  double target_sum = 0.0;
  for (double p : target) target_sum += p;
  const double closed_gap = m.c.gripper_opening_offset_m + m.c.gripper_opening_per_unit_m * target_sum;
  if (!m.WaitForSubscriber(m.gripper_pub)) {
    report.message = "refused: no gripper controller subscribes to " + m.c.gripper_command_topic;
    return report;
  }
  if (!m.MasterOk(/*force=*/true))
    m.Break("stopped: the ROS master at " + RosMasterUri() + " is gone; the gripper command was not sent");
  m.gripper_pub.publish(HoldMsg(m.c.gripper_joint_names, target, m.c.gripper_motion_time_s));
  const Clock::time_point start = Clock::now();
  const Clock::time_point deadline = start + Seconds(m.c.gripper_timeout_s);
  std::deque<std::pair<Clock::time_point, double>> window;  // recent (time, gap) samples
  auto finish = [&](const std::string& message) {
    report.message = message;
    std::lock_guard<std::mutex> lock(m.mu);
    m.frame_after = ros::Time::now();
    return report;
  };
  // Bounded by `deadline`; each pass waits at most 10 ms.
  for (;;) {
    double gap, age_s;
    bool have;
    {
      std::unique_lock<std::mutex> lock(m.mu);
      m.cv.wait_for(lock, std::chrono::milliseconds(10));
      have = m.have_gripper;
      gap = m.opening_m;
      age_s = SecondsSince(m.gripper_received);
    }
    if (!m.MasterOk()) {
      m.broken = true;
      m.broken_reason = "the ROS master at " + RosMasterUri() + " went away during a gripper command";
      throw BackendFailure(m.broken_reason);
    }
    const Clock::time_point now = Clock::now();
    if (have && age_s <= m.c.joint_state_timeout_s) {
      report.opening_m = gap;
      window.emplace_back(now, gap);
      while (!window.empty() && std::chrono::duration<double>(now - window.front().first).count() > m.c.gripper_settle_s)
        window.pop_front();
      double lo = gap, hi = gap;
      for (const auto& [when, g] : window) lo = std::min(lo, g), hi = std::max(hi, g);
      const bool long_enough = SecondsSince(start) >= std::max(m.c.gripper_motion_time_s, m.c.gripper_settle_s);
      if (long_enough && hi - lo <= m.c.gripper_settle_tolerance_m) {
        report.holding = close && gap > closed_gap + m.c.gripper_holding_margin_m;
        return finish("");
      }
    }
    if (now >= deadline) {
      if (!have || age_s > m.c.joint_state_timeout_s)
        return finish("no fresh gripper joint states (" + m.c.gripper_joint_names[0] + ", ...) on " +
                      m.c.joint_states_topic);
      return finish("the gripper did not settle within gripper_timeout_s " + Num(m.c.gripper_timeout_s) + " s");
    }
  }
}

perception::DepthFrame RosBackend::sense() {
  Impl& m = *impl_;
  m.ThrowIfBroken();
  // Like SimBackend: bring the arm home (out of the camera's view) first.
  const ExecutionReport h = home();
  if (!h.reached) throw BackendFailure("sense(): could not bring the arm home: " + h.message);
  // Subscribing to the depth topic needs the master.
  if (!m.MasterOk(/*force=*/true)) m.Break("stopped: the ROS master at " + RosMasterUri() + " is gone; no frame can come");
  ros::Time after;
  {
    std::lock_guard<std::mutex> lock(m.mu);
    after = m.frame_after;
    m.cloud.reset();
    m.image.reset();
  }
  // Subscribed only while waiting, so that a driver that publishes on demand does no work otherwise.
  ros::Subscriber a, b;
  const bool points = m.c.depth_source == RosDepthSource::kPoints;
  if (points) {
    a = m.nh->subscribe<sensor_msgs::PointCloud2>(
        m.c.points_topic, 1,
        boost::function<void(const sensor_msgs::PointCloud2ConstPtr&)>(
            [&m, after](const sensor_msgs::PointCloud2ConstPtr& msg) {
              if (msg->header.stamp <= after) return;
              std::lock_guard<std::mutex> lock(m.mu);
              m.cloud = msg;
              m.cv.notify_all();
            }));
  } else {
    a = m.nh->subscribe<sensor_msgs::Image>(
        m.c.depth_image_topic, 1,
        boost::function<void(const sensor_msgs::ImageConstPtr&)>([&m, after](const sensor_msgs::ImageConstPtr& msg) {
          if (msg->header.stamp <= after) return;
          std::lock_guard<std::mutex> lock(m.mu);
          m.image = msg;
          m.cv.notify_all();
        }));
    b = m.nh->subscribe<sensor_msgs::CameraInfo>(
        m.c.camera_info_topic, 1,
        boost::function<void(const sensor_msgs::CameraInfoConstPtr&)>([&m](const sensor_msgs::CameraInfoConstPtr& msg) {
          std::lock_guard<std::mutex> lock(m.mu);
          m.info = msg;
          m.cv.notify_all();
        }));
  }
  const Clock::time_point deadline = Clock::now() + Seconds(m.c.sense_timeout_s);
  sensor_msgs::PointCloud2ConstPtr cloud;
  sensor_msgs::ImageConstPtr image;
  sensor_msgs::CameraInfoConstPtr info;
  {
    std::unique_lock<std::mutex> lock(m.mu);
    const bool got = m.cv.wait_until(lock, deadline, [&] { return points ? bool(m.cloud) : bool(m.image && m.info); });
    cloud = m.cloud;
    image = m.image;
    info = m.info;
    if (!got) {
      lock.unlock();
      a.shutdown();
      b.shutdown();
      throw BackendFailure("no depth frame on " + (points ? m.c.points_topic : m.c.depth_image_topic + " + " + m.c.camera_info_topic) +
                  " stamped after " + Num(after.toSec()) + " within sense_timeout_s " + Num(m.c.sense_timeout_s) + " s");
    }
  }
  a.shutdown();
  b.shutdown();
  // A malformed message from the camera's driver is the sensor's failure, not the user's bad input.
  perception::DepthFrame frame;
  try {
    frame = points ? DepthFrameFromCloud(*cloud, m.c.intrinsics, m.c.X_BC()) : DepthFrameFromImage(*image, *info, m.c.X_BC());
  } catch (const BadInput& e) {
    throw SensorFailure(std::string("unusable frame from ") + (points ? m.c.points_topic : m.c.depth_image_topic) + ": " +
                        e.what());
  }
  frame.metadata["backend"] = "ros";
  return frame;
}

std::unique_ptr<Backend> MakeRosBackend(const std::string& config_path) {
  return std::make_unique<RosBackend>(LoadRosBackendConfig(config_path));
}

}  // namespace declutter::control
