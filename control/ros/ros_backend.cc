#include "control/ros/ros_backend.h"

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "control/ros/bag.h"
#include "control/ros/ros_messages.h"
#include "control/ros/ros_node.h"
#include "control/ros/trajectory_checks.h"
#include "control/time_parameterization.h"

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
  ros::Publisher sensed_pub, sensed_info_pub;  // the frames perceived, for rosbag (control/ros/bag.h)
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
  ros::Time arm_stamp;    // header stamp of the latest arm joint state

  // The camera pose (house rule 1: found once at start, read afterwards).
  std::unique_ptr<tf2_ros::Buffer> tf_buffer;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener;
  std::string camera_frame;  // the frame checked at start (clouds must be in it)
  bool sim_time = false;     // ROS time follows /clock

  /// Seconds of ROS time since `t0` (simulated time with /use_sim_time, else the wall clock `w0`).
  double Elapsed(const ros::Time& t0, Clock::time_point w0) const {
    return sim_time ? (ros::Time::now() - t0).toSec() : SecondsSince(w0);
  }

  /// X_BC from tf: `frame` in base_frame at `stamp` (0 = latest), waiting at most tf_timeout_s
  /// (wall-clock). Throws Error naming both frames and what tf said.
  Eigen::Isometry3d LookupCamera(const std::string& frame, const ros::Time& stamp) {
    const Clock::time_point deadline = Clock::now() + Seconds(c.tf_timeout_s);
    std::string why;
    // Bounded by `deadline`; each pass waits 10 ms.
    for (;;) {
      if (tf_buffer->canTransform(c.base_frame, frame, stamp, &why)) {
        try {
          return IsometryFromTransform(tf_buffer->lookupTransform(c.base_frame, frame, stamp).transform);
        } catch (const tf2::TransformException& e) {
          why = e.what();
        }
      }
      if (Clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    throw Error("the camera frame \"" + frame + "\" is not known to tf relative to base_frame \"" + c.base_frame +
                "\" (waited tf_timeout_s " + Num(c.tf_timeout_s) + " s" + (why.empty() ? "" : ": " + why) +
                "); publish the camera's calibration on /tf_static (robot_state_publisher or a static_transform_publisher), "
                "or set camera_pose_source \"config\"");
  }

  /// Checks the camera's frame before anything moves: the frame_id of the first CameraInfo on
  /// camera_info_topic (waiting at most connect_timeout_s) must resolve in tf (camera_pose_source
  /// tf) or equal camera_frame (config). Throws Error.
  void CheckCameraFrame() {
    sensor_msgs::CameraInfoConstPtr first;
    ros::Subscriber sub = nh->subscribe<sensor_msgs::CameraInfo>(
        c.camera_info_topic, 1,
        boost::function<void(const sensor_msgs::CameraInfoConstPtr&)>([this, &first](const sensor_msgs::CameraInfoConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mu);
          if (!first) first = msg;
          cv.notify_all();
        }));
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait_until(lock, Clock::now() + Seconds(c.connect_timeout_s), [&] { return bool(first); });
    }
    sub.shutdown();
    std::lock_guard<std::mutex> guard(mu);  // `first` is written under mu
    if (!first)
      throw Error("no sensor_msgs/CameraInfo on " + c.camera_info_topic + " within connect_timeout_s " +
                  Num(c.connect_timeout_s) + " s: it names the camera's frame, which tf must place before anything "
                  "moves (also with camera_pose_source \"config\", to check the frame)");
    camera_frame = first->header.frame_id;
    if (camera_frame.empty()) throw Error("the CameraInfo on " + c.camera_info_topic + " has an empty header.frame_id");
    if (c.camera_pose_source == RosCameraPoseSource::kConfig && camera_frame != c.camera_frame)
      throw Error("the camera publishes in frame \"" + camera_frame + "\" (CameraInfo on " + c.camera_info_topic +
                  "), but the typed-in camera pose is for camera_frame \"" + c.camera_frame +
                  "\": refusing to start (set camera_frame, or use camera_pose_source \"tf\")");
  }

  /// X_BC for a frame in `frame_id` stamped `stamp`; throws SensorFailure on a frame other than the
  /// one checked at start, Error when tf does not know the camera.
  Eigen::Isometry3d CameraPose(const std::string& frame_id, const ros::Time& stamp, const std::string& topic) {
    if (frame_id != camera_frame)
      throw SensorFailure("the depth frame on " + topic + " is in frame \"" + frame_id + "\", not in the camera frame \"" +
                  camera_frame + "\" " +
                  (c.camera_pose_source == RosCameraPoseSource::kTf ? std::string("checked at start")
                                                                    : std::string("of the configuration (camera_frame)")) +
                  ": refusing to place it");
    if (c.camera_pose_source == RosCameraPoseSource::kConfig) return c.X_BC();
    try {
      return LookupCamera(frame_id, stamp);
    } catch (const Error&) {
      return LookupCamera(frame_id, ros::Time(0));  // a static calibration: the latest is the one
    }
  }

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
      arm_stamp = msg->header.stamp;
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
    const ros::Time start_ros = ros::Time::now();
    arm_pub.publish(ToTrajectoryMsg(t, c.joint_names));
    const Clock::time_point start = Clock::now();
    const double duration = t.duration_s();
    // Wall-clock bound for simulated time that runs slower than real time (at least 1/20).
    const Clock::time_point wall_deadline = start + Seconds(20.0 * (duration + c.goal_time_tolerance_s) + 10.0);
    const JointVector& q_goal = t.position.back();
    std::uint64_t seen = 0;
    auto finish = [&](bool reached, const std::string& message) {
      report.reached = reached;
      report.message = message;
      report.duration_s = Elapsed(start_ros, start);
      std::lock_guard<std::mutex> lock(mu);
      frame_after = ros::Time::now();
      return report;
    };
    // Bounded: every pass waits at most 10 ms, and the loop ends at `deadline` at the latest.
    for (;;) {
      JointVector q_meas;
      double age_s;
      std::uint64_t count;
      ros::Time stamp;
      {
        std::unique_lock<std::mutex> lock(mu);
        cv.wait_for(lock, std::chrono::milliseconds(10), [&] { return arm_count != seen; });
        q_meas = q;
        age_s = SecondsSince(arm_received);
        count = arm_count;
        stamp = arm_stamp;
      }
      // On simulated time the measurement's own stamp says when it was taken (the simulation may
      // run ahead of this process by many steps); on the robot, its arrival.
      // (Measurements taken before the command went out are compared with its first sample.)
      const double t_s = sim_time ? std::max(0.0, (stamp - start_ros).toSec()) : SecondsSince(start);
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
      if (Elapsed(start_ros, start) >= duration + c.goal_time_tolerance_s || Clock::now() >= wall_deadline) {
        SendHold(q_meas);
        return finish(false, "stopped: goal not reached within goal_time_tolerance_s " + Num(c.goal_time_tolerance_s) +
                                 " s after the trajectory's end (error " +
                                 Num((q_meas - q_goal).cwiseAbs().maxCoeff()) + " rad); sent a hold");
      }
    }
  }

  /// What sense() perceived, for a recorder: the camera info and the cloud as received (`cloud`), or
  /// the depth frame's cloud where the frame came as an image (`cloud` null). Nothing is serialized
  /// while nobody subscribes.
  void PublishSensed(const perception::DepthFrame& frame, const std::string& frame_id, const ros::Time& stamp,
                     const sensor_msgs::PointCloud2ConstPtr& cloud) {
    if (sensed_pub.getNumSubscribers() == 0) return;
    sensed_info_pub.publish(CameraInfoMsg(frame.intrinsics, frame_id, stamp));
    if (cloud) {
      sensed_pub.publish(cloud);
    } else {
      sensor_msgs::PointCloud2 c = CloudFromDepthFrame(frame, frame_id);
      c.header.stamp = stamp;
      sensed_pub.publish(c);
    }
  }
};

RosBackend::RosBackend(RosBackendConfig config) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  ValidateConfig(config, "RosBackendConfig");
  m.c = std::move(config);
  EnsureRosNode(m.c.master_uri, m.c.node_name, m.c.connect_timeout_s);
  m.nh = std::make_unique<ros::NodeHandle>();
  m.nh->setCallbackQueue(&m.queue);
  m.arm_pub = m.nh->advertise<trajectory_msgs::JointTrajectory>(m.c.arm_command_topic, 10);
  m.gripper_pub = m.nh->advertise<trajectory_msgs::JointTrajectory>(m.c.gripper_command_topic, 10);
  m.sensed_pub = m.nh->advertise<sensor_msgs::PointCloud2>(kSensedPointsTopic, 2);
  m.sensed_info_pub = m.nh->advertise<sensor_msgs::CameraInfo>(kSensedCameraInfoTopic, 2);
  m.joint_sub = m.nh->subscribe<sensor_msgs::JointState>(m.c.joint_states_topic, 50, &Impl::OnJointState, &m,
                                                         ros::TransportHints().tcpNoDelay());
  m.spinner = std::make_unique<ros::AsyncSpinner>(1, &m.queue);
  m.spinner->start();
  m.last_master_check = Clock::now();
  m.sim_time = ros::Time::isSimTime();
  if (m.sim_time) {  // ROS time is 0 until the first /clock
    const Clock::time_point deadline = Clock::now() + Seconds(m.c.connect_timeout_s);
    while (ros::Time::now().isZero()) {
      if (Clock::now() >= deadline)
        throw Error("/use_sim_time is set but nothing publishes /clock (waited connect_timeout_s " +
                    Num(m.c.connect_timeout_s) + " s)");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  m.frame_after = ros::Time::now();
  m.FreshJoints();
  // The camera frame, before anything moves.
  if (m.c.camera_pose_source == RosCameraPoseSource::kTf) {
    m.tf_buffer = std::make_unique<tf2_ros::Buffer>();
    m.tf_listener = std::make_unique<tf2_ros::TransformListener>(*m.tf_buffer, ros::NodeHandle(), /*spin_thread=*/true);
  }
  m.CheckCameraFrame();
  if (m.c.camera_pose_source == RosCameraPoseSource::kTf) m.LookupCamera(m.camera_frame, ros::Time(0));
}

RosBackend::~RosBackend() {
  if (!impl_) return;
  impl_->tf_listener.reset();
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
  return m.Execute(MinimumJerkMove(q_now, q_home, m.c.home_speed_rad_per_s, m.c.home_acceleration_rad_per_s2));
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
  const ros::Time start_ros = ros::Time::now();
  m.gripper_pub.publish(HoldMsg(m.c.gripper_joint_names, target, m.c.gripper_motion_time_s));
  const Clock::time_point start = Clock::now();
  const Clock::time_point wall_deadline = start + Seconds(20.0 * m.c.gripper_timeout_s);  // slow simulated time
  std::deque<std::pair<double, double>> window;  // recent (ROS time since start, gap) samples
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
    const double now = m.Elapsed(start_ros, start);
    if (have && age_s <= m.c.joint_state_timeout_s) {
      report.opening_m = gap;
      window.emplace_back(now, gap);
      while (!window.empty() && now - window.front().first > m.c.gripper_settle_s) window.pop_front();
      double lo = gap, hi = gap;
      for (const auto& [when, g] : window) lo = std::min(lo, g), hi = std::max(hi, g);
      const bool long_enough = now >= std::max(m.c.gripper_motion_time_s, m.c.gripper_settle_s);
      if (long_enough && hi - lo <= m.c.gripper_settle_tolerance_m) {
        report.holding = close && gap > closed_gap + m.c.gripper_holding_margin_m;
        return finish("");
      }
    }
    if (now >= m.c.gripper_timeout_s || Clock::now() >= wall_deadline) {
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
  const std::string& frame_id = points ? cloud->header.frame_id : image->header.frame_id;
  const ros::Time stamp = points ? cloud->header.stamp : image->header.stamp;
  const std::string& topic = points ? m.c.points_topic : m.c.depth_image_topic;
  // A frame that cannot be placed (another frame_id than the one checked at start) or a malformed
  // message from the camera's driver is the sensor's failure, not the user's bad input; tf that no
  // longer knows the camera is the backend's.
  Eigen::Isometry3d X_BC;
  try {
    X_BC = m.CameraPose(frame_id, stamp, topic);
  } catch (const SensorFailure&) {
    throw;
  } catch (const Error& e) {
    throw BackendFailure(e.what());
  }
  perception::DepthFrame frame;
  try {
    frame = points ? DepthFrameFromCloud(*cloud, m.c.intrinsics, X_BC) : DepthFrameFromImage(*image, *info, X_BC);
  } catch (const BadInput& e) {
    throw SensorFailure("unusable frame from " + topic + ": " + e.what());
  }
  frame.metadata["camera_frame"] = frame_id;
  m.PublishSensed(frame, frame_id, stamp, points ? cloud : nullptr);
  frame.metadata["camera_pose_source"] = m.c.camera_pose_source == RosCameraPoseSource::kTf ? "tf" : "config";
  frame.metadata["backend"] = "ros";
  return frame;
}

std::unique_ptr<Backend> MakeRosBackend(const std::string& config_path) {
  return std::make_unique<RosBackend>(LoadConfigFile<RosBackendConfig>(config_path));
}

}  // namespace declutter::control
