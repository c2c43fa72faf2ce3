#include "control/ros/ros_node.h"

#include <ros/master.h>
#include <ros/ros.h>

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "common/error.h"

namespace declutter::control {
namespace {
std::mutex g_mutex;
std::string g_master_uri;
}  // namespace

void EnsureRosNode(const std::string& master_uri, const std::string& node_name, double timeout_s) {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::string uri = master_uri;
  if (uri.empty()) {
    const char* env = std::getenv("ROS_MASTER_URI");
    uri = env ? env : "";
  }
  if (uri.empty()) throw BadInput("no ROS master: set ROS_MASTER_URI or the configuration's master_uri");
  if (!ros::isInitialized()) {
    ros::M_string remappings{{"__master", uri}};
    ros::init(remappings, node_name, ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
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
