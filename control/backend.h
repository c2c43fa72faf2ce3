#pragma once
/// @file
/// The control interface (docs/architecture.md): everything the executor may ask of a robot, simulated
/// (sim/SimBackend) or real (control/ros/RosBackend). The executor uses nothing else.

#include <string>

#include "common/error.h"
#include "control/joint_trajectory.h"
#include "perception/depth_frame.h"

namespace declutter::control {

/// Outcome of `Backend::execute`.
struct ExecutionReport {
  bool reached = false;             ///< the arm ended within tolerance of the trajectory's last sample
  double max_tracking_error_rad = 0.0;  ///< largest joint error against the reference while executing
  double duration_s = 0.0;          ///< time the execution took (simulated time for the simulator)
  std::string message;              ///< why it failed, empty on success
};

/// Gripper commands.
enum class GripperCommand { kOpen, kClose };

/// Outcome of `Backend::gripper`.
struct GripperReport {
  double opening_m = 0.0;  ///< final gap between the fingers
  bool holding = false;    ///< something is held between the fingers (closed on an object)
  std::string message;     ///< why it failed, empty on success
};

/// Thrown by a backend that cannot go on: a broken connection, a physics blow-up. The executor ends
/// the episode with outcome backend_failure and keeps its record.
class BackendFailure : public Error {
 public:
  using Error::Error;
};

/// Thrown by `Backend::sense` when the sensor delivered a frame that cannot be used (a malformed
/// point cloud or image from the camera's driver: wrong fields, sizes or encoding). Not bad input
/// (the user's files were fine) and not a backend failure (the robot can go on): the executor ends
/// the episode with outcome perception_failed and records the reason.
class SensorFailure : public Error {
 public:
  using Error::Error;
};

/// A robot with a depth camera. Calls block until done. Implementations report expected failures
/// (a trajectory not reached, a gripper that did not settle) in the returned reports; they throw
/// `BackendFailure` when they cannot go on (a physics blow-up, a lost connection, no frame within the
/// time-out), `SensorFailure` for an unusable frame, and `declutter::Error` on misuse.
class Backend {
 public:
  virtual ~Backend() = default;
  /// Takes a depth frame (the arm is expected at home, out of the camera's view).
  virtual perception::DepthFrame sense() = 0;
  /// Current arm joint positions.
  virtual JointVector joints() = 0;
  /// Follows `trajectory`, whose first sample must be (near) the current joint positions.
  virtual ExecutionReport execute(const JointTrajectory& trajectory) = 0;
  /// Opens or closes the gripper and waits for it to settle.
  virtual GripperReport gripper(GripperCommand command) = 0;
  /// Moves the arm to its home pose (out of the camera's view).
  virtual ExecutionReport home() = 0;
};

}  // namespace declutter::control
