// `declutter sim-bridge`: the simulated world as a ROS 1 node that behaves like the real robot's
// drivers, so that RosBackend (and `declutter run --backend ros`) can be dry-run against it.

#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "tools/cli.h"

#ifdef DECLUTTER_WITH_ROS
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include "common/error.h"
#include "control/ros/ros_config.h"
#include "control/ros/ros_messages.h"
#include "control/ros/ros_node.h"
#include "control/ros/trajectory_checks.h"
#include "sim/kinect.h"
#include "sim/scene_io.h"
#include "sim/world.h"
#endif

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter sim-bridge --scene FILE [--master URI] [--config FILE] [--seed N] [--no-noise]\n"
    "                            [--cloud-rate-hz HZ] [--duration-s S]\n\n"
    "Runs the simulated world of a scene as a ROS 1 node that behaves like the real robot's drivers,\n"
    "with the topics and joint names of a RosBackend configuration (README \"Running on the real robot\"):\n"
    "  - subscribes to the arm command topic (trajectory_msgs/JointTrajectory, joint_trajectory_controller\n"
    "    semantics: a new command replaces the running one; header stamp 0 = start now; a first point later\n"
    "    than 0 is reached from the current position; no points = hold here) and follows it with the\n"
    "    simulated WAM's joint controller;\n"
    "  - subscribes to the gripper command topic (JointTrajectory; the last point's positions are the\n"
    "    finger slides, gap = gripper_opening_offset_m + sum; a gap at or below the closed gap closes\n"
    "    with the fingers' full force);\n"
    "  - publishes sensor_msgs/JointState (arm + gripper joints) on the joint states topic at 500 Hz, one\n"
    "    message per 2 ms physics step;\n"
    "  - publishes the synthetic Kinect's organized cloud (x, y, z, rgb; frame camera_rgb_optical_frame) on\n"
    "    the points topic, like a Kinect driver's registered points: one frame as soon as a subscriber\n"
    "    connects, then one every 1/HZ s while someone subscribes. RosBackend subscribes only inside\n"
    "    sense(), so with --cloud-rate-hz 0 every sense() gets exactly one capture (the k-th sense is the\n"
    "    k-th capture of the seeded noise, as with SimBackend).\n"
    "  - keeps running when the master goes away (as real drivers do: open connections keep working).\n\n"
    "Simulated time runs in real time: each 2 ms of wall-clock time advances the world by one 2 ms step,\n"
    "because the real drivers do and RosBackend's time-outs are wall-clock. Rendering a cloud takes tens\n"
    "of milliseconds; the physics catches up afterwards (at most 50 steps at once; beyond that the\n"
    "simulation slips behind the wall clock instead of running ahead). Messages are stamped with the\n"
    "wall-clock ROS time that corresponds to their simulated time; clouds with the time of capture.\n\n"
    "options:\n"
    "  --scene FILE         scene file (required), e.g. scenes/isolated_box.json\n"
    "  --master URI         ROS master (default: the config's master_uri, else $ROS_MASTER_URI)\n"
    "  --config FILE        RosBackend configuration for topics, joint names and gripper convention\n"
    "                       (default: the built-in WAM defaults, the same RosBackend uses)\n"
    "  --seed N             seed of the Kinect noise (default 1)\n"
    "  --no-noise           publish clean depth\n"
    "  --cloud-rate-hz HZ   cloud rate while subscribed, 0 = only one per new subscriber (default 5)\n"
    "  --duration-s S       stop after S seconds of wall-clock time (default 0 = until SIGINT/SIGTERM)\n\n"
    "exit codes: 0 stopped by a signal or --duration-s; 2 bad arguments, scene or config;\n"
    "            5 no master at start or the simulation became unstable; 6 built without ROS.\n\n"
    "examples:\n"
    "  rosmaster --core -p 11311 &\n"
    "  declutter sim-bridge --scene scenes/isolated_box.json --master http://127.0.0.1:11311\n";

#ifdef DECLUTTER_WITH_ROS

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

constexpr double kStepS = 0.002;        // MuJoCo time step (naming contract)
constexpr int kMaxCatchUpSteps = 50;    // per loop pass, then the simulation slips

class Bridge {
 public:
  Bridge(const control::RosBackendConfig& c, const sim::Scene& scene, const sim::KinectConfig& kinect, std::uint64_t seed,
         double cloud_rate_hz)
      : c_(c),
        world_(scene),
        kinect_(world_.model(), kinect, seed),
        cloud_period_s_(cloud_rate_hz > 0.0 ? 1.0 / cloud_rate_hz : 0.0) {
    nh_.setCallbackQueue(&queue_);
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>(c.joint_states_topic, 100);
    // A new subscriber gets a frame at once (then one every cloud period while it stays).
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>(
        c.points_topic, 1, ros::SubscriberStatusCallback([this](const ros::SingleSubscriberPublisher&) { new_subscriber_ = true; }),
        ros::SubscriberStatusCallback());
    arm_sub_ = nh_.subscribe<trajectory_msgs::JointTrajectory>(c.arm_command_topic, 10, &Bridge::OnArm, this,
                                                               ros::TransportHints().tcpNoDelay());
    grip_sub_ = nh_.subscribe<trajectory_msgs::JointTrajectory>(c.gripper_command_topic, 10, &Bridge::OnGripper, this,
                                                                ros::TransportHints().tcpNoDelay());
    world_.Forward();
    const Eigen::Isometry3d X_BC = kinect_.renderer().CameraPose(*world_.data());
    const double dp = (X_BC.translation() - c.X_BC().translation()).norm();
    const double da = Eigen::AngleAxisd(X_BC.linear().transpose() * c.X_BC().linear()).angle();
    if (dp > 1e-3 || da > 1e-3)
      std::fprintf(stderr,
                   "sim-bridge: warning: the config's camera pose differs from the simulated camera's by %.4f m, "
                   "%.4f rad: RosBackend will misplace what it sees\n",
                   dp, da);
  }

  /// Runs until a signal, `duration_s` (0 = none), a dead master or an unstable simulation.
  int Run(double duration_s) {
    const auto wall0 = std::chrono::steady_clock::now();
    const ros::Time ros0 = ros::Time::now();
    const double sim0 = world_.time_s();
    std::int64_t steps = 0;
    auto last_cloud = wall0 - std::chrono::seconds(10);
    auto last_master_check = wall0;
    std::fprintf(stderr, "sim-bridge: running (arm on %s, gripper on %s, joint states on %s, cloud on %s)\n",
                 c_.arm_command_topic.c_str(), c_.gripper_command_topic.c_str(), c_.joint_states_topic.c_str(),
                 c_.points_topic.c_str());
    // Bounded by the signal flag, --duration-s and the master check.
    while (!g_stop) {
      const auto now = std::chrono::steady_clock::now();
      const double wall_s = std::chrono::duration<double>(now - wall0).count();
      if (duration_s > 0.0 && wall_s >= duration_s) break;
      if (std::chrono::duration<double>(now - last_master_check).count() > 0.5) {
        last_master_check = now;
        // Like the real drivers, keep going without the master: established connections still work.
        const bool alive = control::RosMasterAlive();
        if (alive != master_alive_)
          std::fprintf(stderr, alive ? "sim-bridge: the ROS master is back\n"
                                     : "sim-bridge: warning: the ROS master went away; still publishing\n");
        master_alive_ = alive;
      }
      queue_.callAvailable();
      std::int64_t due = static_cast<std::int64_t>(wall_s / kStepS) - steps;
      if (due > kMaxCatchUpSteps) {
        slipped_steps_ += due - kMaxCatchUpSteps;
        steps += due - kMaxCatchUpSteps;
        due = kMaxCatchUpSteps;
      }
      for (std::int64_t k = 0; k < due; ++k) {
        StepOnce();
        ++steps;
        PublishJoints(ros0 + ros::Duration(world_.time_s() - sim0 + static_cast<double>(slipped_steps_) * kStepS));
        if (world_.status() != sim::SimStatus::kOk) {
          std::fprintf(stderr, "sim-bridge: the simulation became unstable: %s\n", world_.status_message().c_str());
          return static_cast<int>(ExitCode::kBackendFailure);
        }
      }
      const bool periodic = cloud_period_s_ > 0.0 && cloud_pub_.getNumSubscribers() > 0 &&
                            std::chrono::duration<double>(now - last_cloud).count() >= cloud_period_s_;
      if (periodic || new_subscriber_) {
        new_subscriber_ = false;
        last_cloud = now;
        const ros::Time stamp = ros::Time::now();  // the state being rendered is the state now
        perception::DepthFrame frame = kinect_.Capture(world_.data());
        frame.timestamp_s = stamp.toSec();
        cloud_pub_.publish(control::CloudFromDepthFrame(frame, "camera_rgb_optical_frame"));
      }
      const auto next = wall0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>((steps + 1) * kStepS));
      std::this_thread::sleep_until(next);
    }
    std::fprintf(stderr, "sim-bridge: stopped after %.1f s of simulated time (%lld steps slipped)\n",
                 world_.time_s() - sim0, static_cast<long long>(slipped_steps_));
    return static_cast<int>(ExitCode::kOk);
  }

 private:
  void StepOnce() {
    if (trajectory_) {
      control::JointVector q, qd;
      control::SampleTrajectory(*trajectory_, world_.time_s() - trajectory_start_s_, &q, &qd);
      world_.SetArmTarget(q, qd);
    }
    world_.Step(1);
  }

  void PublishJoints(const ros::Time& stamp) {
    sensor_msgs::JointState js;
    js.header.stamp = stamp;
    js.name = c_.joint_names;
    const sim::ArmVector q = world_.ArmPositions(), qd = world_.ArmVelocities();
    js.position.assign(q.data(), q.data() + sim::kArmJoints);
    js.velocity.assign(qd.data(), qd.data() + sim::kArmJoints);
    const mjData* d = world_.data();
    for (std::size_t i = 0; i < c_.gripper_joint_names.size(); ++i) {
      js.name.push_back(c_.gripper_joint_names[i]);
      // Finger slides qpos[7], qpos[8] (sim/world.h), scaled to the configured convention.
      const double slide = i < 2 ? d->qpos[7 + i] : 0.0;
      js.position.push_back(slide / c_.gripper_opening_per_unit_m);
      js.velocity.push_back(i < 2 ? d->qvel[7 + i] / c_.gripper_opening_per_unit_m : 0.0);
    }
    joint_pub_.publish(js);
  }

  void OnArm(const trajectory_msgs::JointTrajectoryConstPtr& msg) {
    const control::JointVector q_now = world_.ArmPositions();
    if (msg->points.empty()) {  // JTC: an empty trajectory stops and holds the current position
      trajectory_.reset();
      world_.SetArmTarget(q_now);
      return;
    }
    control::JointTrajectory t;
    try {
      t = control::FromTrajectoryMsg(*msg, c_.joint_names, "arm command on " + c_.arm_command_topic);
    } catch (const BadInput& e) {
      std::fprintf(stderr, "sim-bridge: rejected command: %s\n", e.what());
      return;
    }
    if (t.time_s[0] > 0.0) {  // reach the first point from where the arm is
      t.time_s.insert(t.time_s.begin(), 0.0);
      t.position.insert(t.position.begin(), q_now);
      if (!t.velocity.empty()) t.velocity.insert(t.velocity.begin(), control::JointVector::Zero());
    }
    trajectory_start_s_ = world_.time_s();
    trajectory_ = std::move(t);
  }

  void OnGripper(const trajectory_msgs::JointTrajectoryConstPtr& msg) {
    if (msg->points.empty()) return;
    const auto& p = msg->points.back();
    double sum = 0.0;
    for (std::size_t i = 0; i < c_.gripper_joint_names.size(); ++i) {
      std::size_t k = 0;
      while (k < msg->joint_names.size() && msg->joint_names[k] != c_.gripper_joint_names[i]) ++k;
      if (k >= msg->joint_names.size() || k >= p.positions.size()) {
        std::fprintf(stderr, "sim-bridge: rejected gripper command without joint %s\n", c_.gripper_joint_names[i].c_str());
        return;
      }
      sum += p.positions[k];
    }
    const double gap = c_.gripper_opening_offset_m + c_.gripper_opening_per_unit_m * sum;
    if (gap <= world_.gripper().closed_width_m + 1e-6) {
      world_.CloseGripper();
    } else {
      world_.SetGripperOpening(gap);
    }
  }

  control::RosBackendConfig c_;
  sim::SimWorld world_;
  sim::SyntheticKinect kinect_;
  double cloud_period_s_;
  ros::NodeHandle nh_;
  ros::CallbackQueue queue_;
  ros::Publisher joint_pub_, cloud_pub_;
  ros::Subscriber arm_sub_, grip_sub_;
  std::optional<control::JointTrajectory> trajectory_;
  double trajectory_start_s_ = 0.0;
  std::int64_t slipped_steps_ = 0;
  bool master_alive_ = true;
  std::atomic<bool> new_subscriber_{false};
};

int RunSimBridge(const std::vector<std::string>& tokens) {
  Args args(tokens,
            {{"scene"}, {"master"}, {"config"}, {"seed"}, {"no-noise", false}, {"cloud-rate-hz"}, {"duration-s"}},
            "sim-bridge");
  args.RequirePositional(0, "no positional arguments");
  const sim::Scene scene = sim::LoadScene(args.RequiredStr("scene"));
  control::RosBackendConfig c;
  if (args.Has("config")) c = control::LoadRosBackendConfig(args.Str("config", ""));
  if (args.Has("master")) c.master_uri = args.Str("master", "");
  const double rate_hz = args.Double("cloud-rate-hz", 5.0);
  if (!(rate_hz >= 0.0 && rate_hz <= 30.0)) throw BadInput("sim-bridge: --cloud-rate-hz must be in [0, 30]");
  const double duration_s = args.Double("duration-s", 0.0);
  if (!(duration_s >= 0.0)) throw BadInput("sim-bridge: --duration-s must be >= 0");
  sim::KinectConfig kinect;
  kinect.labels = false;  // a real Kinect has no ground truth
  kinect.noise.enabled = !args.Has("no-noise");
  const std::uint64_t seed = args.Seed("seed", 1);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    control::EnsureRosNode(c.master_uri, "declutter_sim_bridge", c.connect_timeout_s);
  } catch (const BadInput&) {
    throw;
  } catch (const Error& e) {
    std::fprintf(stderr, "sim-bridge: %s\n", e.what());
    return static_cast<int>(ExitCode::kBackendFailure);
  }
  int code;
  {
    Bridge bridge(c, scene, kinect, seed, rate_hz);
    code = bridge.Run(duration_s);
  }
  ros::shutdown();
  return code;
}

#else

int RunSimBridge(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"scene"}, {"master"}, {"config"}, {"seed"}, {"no-noise", false}, {"cloud-rate-hz"}, {"duration-s"}},
            "sim-bridge");
  std::fprintf(stderr,
               "sim-bridge: this declutter was built without ROS (DECLUTTER_WITH_ROS=OFF); install the ROS 1 "
               "packages (tools/setup.sh) and rebuild\n");
  return static_cast<int>(ExitCode::kUnavailable);
}

#endif

const bool kRegistered = RegisterCommand(
    {"sim-bridge", "run the simulated world as a ROS node behaving like the real robot's drivers", kHelp, &RunSimBridge});

}  // namespace
}  // namespace declutter::tools
