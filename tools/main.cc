// declutter: the thin dispatcher. A command loads only what it uses: the subcommands live in
// per-domain programs under libexec/ next to this binary, each linked (with --as-needed) against
// just the libraries its commands need, and this program, which links none of them, runs the one
// that holds the command (execv: same process id, arguments, environment and exit code).
//
//   declutter-plan   plan, validate, bench planner, bench startup     (the PDDL planner alone)
//   declutter-scene  scene, info                                       (MuJoCo physics, no renderer)
//   declutter-core   run, replay, batch, merge, report, perceive, predicates, render, config, the other benches
//                    (MuJoCo, the off-screen renderer, PCL without its VTK parts, FCL)
//   declutter-ros    sim-bridge, robot-description, bench ros, run --backend ros,
//                    perceive/predicates --bag                         (ROS 1)
//
// The table below must name every command and bench area of those programs with the summary they
// register; tests/tools/cli_dispatch_test.cc checks it against each program's `--commands`.

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common/paths.h"

namespace {

struct Route {
  const char* name;
  const char* program;  ///< libexec/declutter-<program>
  const char* summary;
};

// Exit codes used here (README "Exit codes"; tools/cli.h holds the enum for the programs).
constexpr int kBadInput = 2;
constexpr int kInternalError = 1;

const std::vector<Route>& Commands() {
  static const std::vector<Route> k = {
      {"batch", "core", "run many seeded random episodes (parallel, shardable, resumable)"},
      {"bench", "", "run a benchmark (declutter bench --help lists the areas)"},
      {"config", "core", "list every config's fields, write the defaults, check a file"},
      {"info", "scene", "print the build and model summary"},
      {"merge", "core", "combine batch/shard results into one summary; compare two arms"},
      {"perceive", "core", "render a scene's Kinect frame, segment it, compare with ground truth"},
      {"plan", "plan", "solve a PDDL task (built-in planner or Fast Downward)"},
      {"predicates", "core", "symbolic state (facts with reasons) of a scene, with a top view"},
      {"render", "core", "render a scene's synthetic Kinect frame (depth, RGB, labels, cloud)"},
      {"replay", "core", "re-run a recorded episode and check it reproduces"},
      {"report", "core", "write a static HTML report of an episode or a batch"},
      {"run", "core", "run one clearing episode in the simulator and record it"},
      {"robot-description", "ros", "print the WAM + gripper + camera URDF for robot_state_publisher and RViz"},
      {"scene", "scene", "generate a random clutter scene, or check a scene file"},
      {"sim-bridge", "ros", "run the simulated world as a ROS node behaving like the real robot's drivers"},
      {"validate", "plan", "check a plan against a PDDL domain and problem"},
  };
  return k;
}

const std::vector<Route>& Benches() {
  static const std::vector<Route> k = {
      {"episodes", "core", "full clearing episodes over seeded random scenes"},
      {"grasp-width", "core", "physical grasps of boxes near the gripper's opening"},
      {"ik", "core", "IK solve rate and time (TRAC-IK protocol)"},
      {"memory", "core", "resident memory over many steps in one process (leaks over time)"},
      {"motion", "core", "grasp/push motion build time, sim real-time factor, trial success"},
      {"perception", "core", "segmentation accuracy vs ground truth and per-stage times"},
      {"planner", "plan", "built-in planner on random table-clearing problems"},
      {"predicates", "core", "symbolic state time for 1, 5, 10, 20 objects (target 20 ms at 10)"},
      {"render", "core", "synthetic Kinect: render, noise model, cloud conversion per frame"},
      {"ros", "ros", "RosBackend against sim-bridge: joint-state rate, tracking, sense latency"},
      {"sim", "core", "physics steps/s of the full world vs bare mj_step"},
      {"startup", "plan", "start-up time and loaded libraries of every subcommand (median of N runs)"},
  };
  return k;
}

const Route* Find(const std::vector<Route>& routes, const std::string& name) {
  for (const Route& r : routes)
    if (name == r.name) return &r;
  return nullptr;
}

void PrintTopHelp() {
  std::printf(
      "declutter — a testbed for robots that clear cluttered tables by pushing and grasping\n"
      "(a Barrett WAM with a two-finger gripper, a Kinect looking down, MuJoCo physics).\n\n"
      "usage: declutter <command> [options]    (declutter <command> --help for details)\n\n"
      "commands:\n");
  for (const Route& r : Commands()) std::printf("  %-17s %s\n", r.name, r.summary);
  std::printf(
      "\nexit codes: 0 ok, 1 internal error, 2 bad input, 3 no plan / not cleared, 4 time or step budget,\n"
      "            5 backend failure, 6 optional tool unavailable, 7 mismatch (validate, replay),\n"
      "            8 perception failed (no table in view, unusable depth frame)\n"
      "data files are read from %s (override with DECLUTTER_DATA_DIR)\n",
      declutter::DataRoot().c_str());
}

void PrintBenchHelp() {
  std::printf(
      "usage: declutter bench <area> [options]    (declutter bench <area> --help for details)\n\n"
      "Benchmarks print a table with the median, the spread and the reference target.\nareas:\n");
  for (const Route& r : Benches()) std::printf("  %-12s %s\n", r.name, r.summary);
}

std::string ExeDir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string path(buf, static_cast<std::size_t>(n));
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

/// The program for `declutter ARGS` ("" with a message on stderr if there is none).
std::string ProgramFor(const std::vector<std::string>& args) {
  const std::string& name = args[0];
  const Route* route = Find(Commands(), name);
  if (!route) {
    std::fprintf(stderr, "declutter: unknown command '%s' (see 'declutter --help')\n", name.c_str());
    return "";
  }
  std::string program = route->program;
  if (name == "bench") {
    if (args.size() < 2 || args[1].empty() || args[1][0] == '-') return "";  // the bench help, here
    const Route* area = Find(Benches(), args[1]);
    if (!area) {
      std::fprintf(stderr, "declutter: error: declutter bench: unknown area '%s' (see 'declutter bench --help')\n",
                   args[1].c_str());
      return "";
    }
    program = area->program;
  }
  if (name == "run") {
    // `run --backend ros` drives a robot over ROS: only declutter-ros links it.
    for (std::size_t i = 1; i < args.size(); ++i)
      if (args[i] == "--backend=ros" || (args[i] == "--backend" && i + 1 < args.size() && args[i + 1] == "ros")) program = "ros";
  }
  if (name == "perceive" || name == "predicates") {
    // `--bag FILE` reads a rosbag: only declutter-ros links ROS.
    for (std::size_t i = 1; i < args.size(); ++i)
      if (args[i] == "--bag" || args[i].rfind("--bag=", 0) == 0) program = "ros";
  }
  return ExeDir() + "/libexec/declutter-" + program;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    PrintTopHelp();
    return args.empty() ? kBadInput : 0;
  }
  if (args[0] == "--version") {
    std::printf("declutter %s\n", declutter::BuildRevision().c_str());
    return 0;
  }
  if (args[0] == "bench" && (args.size() == 1 || args[1] == "--help" || args[1] == "-h")) {
    PrintBenchHelp();
    return args.size() == 1 ? kBadInput : 0;
  }
  const bool which = args[0] == "--which";  // `declutter --which CMD ...`: the program that would run
  const std::vector<std::string> command(args.begin() + (which ? 1 : 0), args.end());
  if (command.empty()) {
    std::fprintf(stderr, "declutter: --which needs a command\n");
    return kBadInput;
  }
  const std::string program = ProgramFor(command);
  if (program.empty()) return kBadInput;
  if (which) {
    std::printf("%s\n", program.c_str());
    return 0;
  }
  std::vector<char*> child_argv;
  child_argv.push_back(const_cast<char*>(program.c_str()));
  for (int i = which ? 2 : 1; i < argc; ++i) child_argv.push_back(argv[i]);
  child_argv.push_back(nullptr);
  ::execv(program.c_str(), child_argv.data());
  std::fprintf(stderr, "declutter: cannot run %s: %s (is the build complete? cmake --build build)\n", program.c_str(),
               std::strerror(errno));
  return kInternalError;
}
