#pragma once
/// @file
/// This process's ROS 1 node. roscpp allows one node per process, initialised once: every ROS user
/// in declutter (RosBackend, the sim bridge, the tests) goes through `EnsureRosNode`.

#include <string>

namespace declutter::control {

/// Initialises and starts this process's ROS node (once; later calls only check). `master_uri`
/// empty = $ROS_MASTER_URI. Waits at most `timeout_s` for the master to answer. Master calls inside
/// roscpp (advertise, subscribe, unregister) are bounded by `timeout_s` too, so nothing blocks
/// forever when the master goes away. Throws BadInput if no master URI is known; Error if the node
/// was already initialised for another master, or the master does not answer in time.
void EnsureRosNode(const std::string& master_uri, const std::string& node_name, double timeout_s);
/// True if the ROS master answers now (one XML-RPC call; false at once when it is gone).
bool RosMasterAlive();
/// The master URI this process's node uses ("" before EnsureRosNode).
std::string RosMasterUri();

}  // namespace declutter::control
