// `declutter bench ros`: RosBackend against `declutter sim-bridge` over a private rosmaster on
// loopback: joint-state rate and latency, execution overhead and tracking error, sense latency.

#include <cstdio>
#include <string>
#include <vector>

#include "tools/cli.h"

#ifdef DECLUTTER_WITH_ROS
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <mutex>

#include "common/error.h"
#include "common/paths.h"
#include "common/rng.h"
#include "common/stats.h"
#include "control/time_parameterization.h"
#include "control/ros/ros_backend.h"
#include "control/ros/ros_messages.h"
#include "control/ros/ros_node.h"
#include "control/ros/trajectory_checks.h"
#endif

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench ros [--scene FILE] [--moves N] [--senses N] [--seed S]\n"
    "\n"
    "Starts a private rosmaster on a free loopback port and `declutter sim-bridge` (real-time simulated\n"
    "WAM, Kinect with --cloud-rate-hz 0), connects a RosBackend with the default configuration, and\n"
    "measures, printing median, p10 and p90:\n"
    "  joint-state interval    time between /joint_states arrivals        target: 2 ms (500 Hz)\n"
    "  joint-state age         arrival time - header stamp                target: << joint_state_timeout_s\n"
    "  execute overhead        execute() wall time - trajectory duration  target: < goal_time_tolerance_s\n"
    "  tracking error          max |q - reference| per move               target: < path_tolerance_rad\n"
    "  sense latency           sense() wall time (subscribe, render, transfer, convert)\n"
    "Moves: N seeded random rest-to-rest moves from home (joints 1, 2, 4 within +-0.4 rad, peak\n"
    "0.8 rad/s), each followed by home(). Needs rosmaster on $PATH (exit code 6 otherwise).\n"
    "\n"
    "options:\n"
    "  --scene FILE   scene for the bridge (default scenes/isolated_box.json)\n"
    "  --moves N      number of moves (default 6)\n"
    "  --senses N     number of sense() calls at home (default 5)\n"
    "  --seed S       seed of the move targets (default 1)\n"
    "\n"
    "example:\n"
    "  declutter bench ros --moves 6 --senses 5\n";

#ifdef DECLUTTER_WITH_ROS

using Clock = std::chrono::steady_clock;

void PrintRow(const char* name, const char* unit, const std::vector<double>& v, const std::string& target) {
  if (v.empty()) {
    std::printf("%-22s %-5s %9s %9s %9s %6s   %s\n", name, unit, "-", "-", "-", "0", target.c_str());
    return;
  }
  const Summary s = Summarize(v);
  std::printf("%-22s %-5s %9.3f %9.3f %9.3f %6zu   %s\n", name, unit, s.median, s.p10, s.p90, v.size(), target.c_str());
}

// The moves' execution overheads and tracking errors, and how many reached their goal.
struct MoveStats {
  std::vector<double> overhead_ms, tracking_rad;
  int reached = 0, attempted = 0;
};

// `moves` seeded random rest-to-rest moves from home (joints 1, 2, 4 within +-0.4 rad, within the
// limits less 0.05 rad, peak 0.8 rad/s), each followed by home().
MoveStats RunMoves(const control::RosBackendConfig& c, int moves, Rng* rng, control::RosBackend* backend) {
  MoveStats m;
  for (int k = 0; k < moves; ++k) {
    control::JointVector target = c.home_q();
    for (int j : {0, 1, 3}) target(j) += rng->Uniform(-0.4, 0.4);
    for (int j = 0; j < control::kNumJoints; ++j)
      target(j) = std::clamp(target(j), c.joint_lower_rad[j] + 0.05, c.joint_upper_rad[j] - 0.05);
    const control::JointTrajectory t = control::MinimumJerkMove(backend->joints(), target, 0.8, 4.0);
    const control::ExecutionReport r = backend->execute(t);
    ++m.attempted;
    if (r.reached) ++m.reached;
    else std::fprintf(stderr, "bench ros: move %d: %s\n", k, r.message.c_str());
    m.overhead_ms.push_back(1e3 * (r.duration_s - t.duration_s()));
    m.tracking_rad.push_back(r.max_tracking_error_rad);
    const control::ExecutionReport h = backend->home();
    if (!h.reached) std::fprintf(stderr, "bench ros: home after move %d: %s\n", k, h.message.c_str());
  }
  return m;
}

// The wall time of `senses` sense() calls [ms].
std::vector<double> SenseLatencies(int senses, control::RosBackend* backend) {
  std::vector<double> sense_ms;
  for (int k = 0; k < senses; ++k) {
    const auto s0 = Clock::now();
    backend->sense();
    sense_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - s0).count());
  }
  return sense_ms;
}

int RunBenchRos(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"scene"}, {"moves"}, {"senses"}, {"seed"}}, "bench ros");
  args.RequirePositional(0, "no positional arguments");
  const std::string scene = args.Str("scene", DataPath("scenes/isolated_box.json"));
  const int moves = static_cast<int>(args.IntInRange("moves", 6, 1, 100));
  const int senses = static_cast<int>(args.IntInRange("senses", 5, 0, 100));
  Rng rng(args.Seed("seed", 1));
  const std::string rosmaster = control::FindOnPath("rosmaster");
  if (rosmaster.empty()) {
    std::fprintf(stderr, "bench ros: rosmaster not found on $PATH (install python3-rosmaster)\n");
    return static_cast<int>(ExitCode::kUnavailable);
  }
  char tmpl[] = "/tmp/declutter-bench-ros-XXXXXX";
  if (!::mkdtemp(tmpl)) throw Error("bench ros: mkdtemp failed");
  const std::string dir = tmpl;
  ::setenv("ROS_IP", "127.0.0.1", 1);
  control::LocalRosMaster master(rosmaster, dir);
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) throw Error("bench ros: cannot find this executable");
  self[n] = '\0';
  const pid_t bridge = control::SpawnProcess({self, "sim-bridge", "--scene", scene, "--master", master.uri(),
                                              "--cloud-rate-hz", "0", "--duration-s", "900"},
                                             dir + "/sim_bridge.log");
  struct BridgeGuard {
    pid_t pid;
    ~BridgeGuard() {
      ::kill(pid, SIGTERM);
      control::ReapProcess(pid, 10.0);
    }
  } guard{bridge};

  control::RosBackendConfig c;
  c.master_uri = master.uri();
  c.node_name = "declutter_bench";
  c.connect_timeout_s = 30.0;
  c.sense_timeout_s = 10.0;
  control::EnsureRosNode(c.master_uri, c.node_name, c.connect_timeout_s);

  // Our own listener on /joint_states: arrival intervals and ages.
  std::mutex mu;
  std::vector<double> interval_ms, age_ms;
  Clock::time_point last{};
  bool recording = false;
  ros::NodeHandle nh;
  ros::CallbackQueue queue;
  nh.setCallbackQueue(&queue);
  ros::Subscriber sub = nh.subscribe<sensor_msgs::JointState>(
      c.joint_states_topic, 1000,
      boost::function<void(const sensor_msgs::JointStateConstPtr&)>([&](const sensor_msgs::JointStateConstPtr& m) {
        const Clock::time_point now = Clock::now();
        const double age = (ros::Time::now() - m->header.stamp).toSec() * 1e3;
        std::lock_guard<std::mutex> lock(mu);
        if (recording) {
          if (last != Clock::time_point{}) interval_ms.push_back(std::chrono::duration<double, std::milli>(now - last).count());
          age_ms.push_back(age);
        }
        last = now;
      }),
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::AsyncSpinner spinner(1, &queue);
  spinner.start();

  const auto t0 = Clock::now();
  control::RosBackend backend(c);
  const double connect_s = std::chrono::duration<double>(Clock::now() - t0).count();
  {
    std::lock_guard<std::mutex> lock(mu);
    recording = true;
  }
  const MoveStats m = RunMoves(c, moves, &rng, &backend);
  const std::vector<double> sense_ms = SenseLatencies(senses, &backend);
  {
    std::lock_guard<std::mutex> lock(mu);
    recording = false;
  }
  spinner.stop();
  sub.shutdown();

  std::printf("declutter bench ros: RosBackend <-> sim-bridge over rosmaster %s (connect %.1f s)\n",
              master.uri().c_str(), connect_s);
  std::printf("%-22s %-5s %9s %9s %9s %6s   %s\n", "metric", "unit", "median", "p10", "p90", "n", "target");
  std::vector<double> intervals, ages;
  {
    std::lock_guard<std::mutex> lock(mu);
    intervals = interval_ms;
    ages = age_ms;
  }
  PrintRow("joint-state interval", "ms", intervals, "2 ms (500 Hz)");
  PrintRow("joint-state age", "ms", ages, "<< " + std::to_string(static_cast<int>(1e3 * c.joint_state_timeout_s)) + " ms");
  PrintRow("execute overhead", "ms", m.overhead_ms,
           "< " + std::to_string(static_cast<int>(1e3 * c.goal_time_tolerance_s)) + " ms");
  PrintRow("tracking error", "rad", m.tracking_rad, "< " + std::to_string(c.path_tolerance_rad).substr(0, 4) + " rad");
  PrintRow("sense latency", "ms", sense_ms, "< " + std::to_string(static_cast<int>(1e3 * c.sense_timeout_s)) + " ms");
  std::printf("moves reached: %d / %d\n", m.reached, m.attempted);
  return m.reached == m.attempted ? static_cast<int>(ExitCode::kOk) : static_cast<int>(ExitCode::kBackendFailure);
}

#else

int RunBenchRos(const std::vector<std::string>&) {
  std::fprintf(stderr, "bench ros: this declutter was built without ROS (DECLUTTER_WITH_ROS=OFF)\n");
  return static_cast<int>(ExitCode::kUnavailable);
}

#endif

const bool kRegistered =
    RegisterBench({"ros", "RosBackend against sim-bridge: joint-state rate, tracking, sense latency", kHelp, &RunBenchRos});

}  // namespace
}  // namespace declutter::tools
