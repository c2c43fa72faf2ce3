#include "control/ros/ros_node.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ros/master.h>
#include <ros/ros.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>

#include "common/error.h"

namespace declutter::control {
namespace {
std::mutex g_mutex;
std::string g_master_uri;
std::map<std::string, std::string> g_arguments;  // SetRosArguments
}  // namespace

void SetRosArguments(const std::vector<std::string>& args) {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (const std::string& a : args) {
    const std::size_t at = a.find(":=");
    if (at == std::string::npos || at == 0 || at + 2 == a.size())
      throw BadInput("ROS argument '" + a + "': expected NAME:=VALUE");
    g_arguments[a.substr(0, at)] = a.substr(at + 2);
  }
}

void EnsureRosNode(const std::string& master_uri, const std::string& node_name, double timeout_s) {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::string uri = master_uri;
  if (const auto it = g_arguments.find("__master"); it != g_arguments.end()) uri = it->second;
  if (uri.empty()) {
    const char* env = std::getenv("ROS_MASTER_URI");
    uri = env ? env : "";
  }
  if (uri.empty()) throw BadInput("no ROS master: set ROS_MASTER_URI or the configuration's master_uri");
  if (!ros::isInitialized()) {
    ros::M_string remappings(g_arguments.begin(), g_arguments.end());
    remappings["__master"] = uri;
    // __name in the remappings overrides node_name (roscpp); /rosout gets this node's log messages.
    ros::init(remappings, node_name, ros::init_options::NoSigintHandler);
    g_master_uri = uri;
  } else if (uri != g_master_uri) {
    throw Error("this process's ROS node already uses the master " + g_master_uri + ", not " + uri);
  }
  ros::master::setRetryTimeout(ros::WallDuration(timeout_s));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!ros::master::check()) {
    if (std::chrono::steady_clock::now() >= deadline)
      throw Error("the ROS master at " + uri + " does not answer (waited " + std::to_string(timeout_s) + " s)");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!ros::isStarted()) ros::start();
}

bool RosMasterAlive() { return ros::isInitialized() && ros::master::check(); }

std::string RosMasterUri() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_master_uri;
}

}  // namespace declutter::control

// ---- child processes and a private master ----

namespace declutter::control {

int FreeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw Error("FreeLoopbackPort: socket() failed");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0;
  ::close(fd);
  if (!ok) throw Error("FreeLoopbackPort: cannot bind a loopback port");
  return ntohs(addr.sin_port);
}

pid_t SpawnProcess(const std::vector<std::string>& argv, const std::string& log_path) {
  DECLUTTER_THROW_UNLESS(!argv.empty());
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("SpawnProcess: fork failed for " + argv[0]);
  if (pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  return pid;
}

void ReapProcess(pid_t pid, double timeout_s) {
  if (pid <= 0) return;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const pid_t r = ::waitpid(pid, nullptr, WNOHANG);
    if (r == pid || r < 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

bool MasterAnswers(const std::string& uri) {
  const std::string prefix = "http://127.0.0.1:";
  DECLUTTER_THROW_UNLESS(uri.rfind(prefix, 0) == 0, uri);
  const int port = std::stoi(uri.substr(prefix.size()));
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return ok;
}

std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string rest = path ? path : "";
  // Bounded: one pass over the entries of $PATH.
  while (!rest.empty()) {
    const std::size_t colon = rest.find(':');
    const std::string dir = rest.substr(0, colon);
    rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

LocalRosMaster::LocalRosMaster(const std::string& rosmaster, const std::string& dir, double timeout_s)
    : rosmaster_(rosmaster), dir_(dir) {
  port_ = FreeLoopbackPort();
  uri_ = "http://127.0.0.1:" + std::to_string(port_);
  Start(timeout_s);
}

LocalRosMaster::~LocalRosMaster() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  ReapProcess(pid_, 5.0);
}

void LocalRosMaster::Kill() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  ReapProcess(pid_, 5.0);
  pid_ = 0;
}

void LocalRosMaster::Restart(double timeout_s) {
  Kill();
  Start(timeout_s);
}

void LocalRosMaster::Start(double timeout_s) {
  // rosmaster writes its logs under ROS_HOME / ROS_LOG_DIR: keep them in `dir`.
  ::setenv("ROS_HOME", dir_.c_str(), 1);
  ::setenv("ROS_LOG_DIR", dir_.c_str(), 1);
  pid_ = SpawnProcess({rosmaster_, "--core", "-p", std::to_string(port_), "-w", "2"}, dir_ + "/rosmaster.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!MasterAnswers(uri_)) {
    if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
      pid_ = 0;
      throw Error("rosmaster (" + rosmaster_ + ") exited at once; see " + dir_ + "/rosmaster.log");
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      Kill();
      throw Error("rosmaster did not answer at " + uri_ + " within " + std::to_string(timeout_s) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace declutter::control
