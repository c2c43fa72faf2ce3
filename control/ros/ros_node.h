#pragma once
/// @file
/// This process's ROS 1 node. roscpp allows one node per process, initialised once: every ROS user
/// in declutter (RosBackend, the sim bridge, the tests) goes through `EnsureRosNode`.

#include <sys/types.h>

#include <string>
#include <vector>

namespace declutter::control {

/// Initialises and starts this process's ROS node (once; later calls only check). `master_uri`
/// empty = $ROS_MASTER_URI. Waits at most `timeout_s` for the master to answer. Master calls inside
/// roscpp (advertise, subscribe, unregister) are bounded by `timeout_s` too, so nothing blocks
/// forever when the master goes away. Throws BadInput if no master URI is known; Error if the node
/// was already initialised for another master, or the master does not answer in time.
void EnsureRosNode(const std::string& master_uri, const std::string& node_name, double timeout_s);
/// ROS command-line arguments for this process's node, given before EnsureRosNode: remappings
/// (`from:=to`) and the special keys roscpp knows (`__name:=`, `__ns:=`, `__log:=`, `__ip:=`,
/// `__hostname:=`, `__master:=`). `__name` overrides EnsureRosNode's node name, `__master` its master
/// URI. Throws BadInput for an argument without ":=".
void SetRosArguments(const std::vector<std::string>& args);

/// True if the ROS master answers now (one XML-RPC call; false at once when it is gone).
bool RosMasterAlive();
/// The master URI this process's node uses ("" before EnsureRosNode).
std::string RosMasterUri();

}  // namespace declutter::control

namespace declutter::control {

/// A free TCP port on 127.0.0.1 (bound to port 0 and released; another process may take it first).
int FreeLoopbackPort();
/// Starts `argv` (argv[0] an executable path) as a child process with stdout and stderr appended to
/// `log_path`; returns its pid. Throws Error if fork fails.
pid_t SpawnProcess(const std::vector<std::string>& argv, const std::string& log_path);
/// Waits at most `timeout_s` for child `pid` to exit, then SIGKILLs and reaps it.
void ReapProcess(pid_t pid, double timeout_s);

/// A private `rosmaster --core` on a free loopback port, for dry runs, tests and benchmarks: started
/// by the constructor (which waits at most `timeout_s` for it to answer), SIGTERMed and reaped by the
/// destructor. Does not initialise this process's node (see EnsureRosNode).
class LocalRosMaster {
 public:
  /// `rosmaster` is the executable's path; `dir` receives its log (and serves as ROS_HOME for it).
  /// Throws Error if it does not answer within `timeout_s`.
  LocalRosMaster(const std::string& rosmaster, const std::string& dir, double timeout_s = 20.0);
  ~LocalRosMaster();
  LocalRosMaster(const LocalRosMaster&) = delete;
  LocalRosMaster& operator=(const LocalRosMaster&) = delete;

  /// http://127.0.0.1:PORT
  const std::string& uri() const { return uri_; }
  /// Kills the master at once (SIGKILL): "the master goes away".
  void Kill();
  /// Starts it again on the same port (after Kill) and waits at most `timeout_s` for it.
  void Restart(double timeout_s = 20.0);

 private:
  void Start(double timeout_s);
  std::string rosmaster_, dir_, uri_;
  int port_ = 0;
  pid_t pid_ = 0;
};

/// True if something accepts connections at `uri` (http://127.0.0.1:PORT only; no node needed).
bool MasterAnswers(const std::string& uri);
/// The full path of executable `name` on $PATH, or "" if there is none.
std::string FindOnPath(const std::string& name);

}  // namespace declutter::control
