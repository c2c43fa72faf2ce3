#pragma once
/// @file
/// `SimBackend`: the control interface (control/backend.h) over a MuJoCo `SimWorld`. Trajectories are
/// interpolated (control::TrajectoryReference, cubic Hermite) every 2 ms physics step and tracked by the
/// world's joint controller (PD + gravity compensation, 500 Hz); the fingers are the world's position
/// servos, so a grasp holds an object only by contact friction. Nothing is deleted, welded or
/// teleported. `sense()` moves the arm home (out of the camera's view) and renders the Kinect frame
/// through the renderer given at construction.

#include <functional>
#include <string>
#include <vector>

#include "control/backend.h"
#include "control/joint_trajectory.h"
#include "sim/kinect.h"
#include "sim/world.h"

namespace declutter::sim {

/// The fields of SimBackendConfig (common/config_fields.h).
#define DECLUTTER_SIM_BACKEND_CONFIG_FIELDS(FIELD)                                                                     \
  FIELD(double, start_tolerance_rad, 0.05, Positive(), "a trajectory's first sample must be this close to the joints") \
  FIELD(double, reached_tolerance_rad, 0.02, Positive(), "execute(): final joint error counted as \"reached\"")        \
  FIELD(double, settle_max_s, 1.0, NonNegative(), "execute(): extra time holding the last sample to reach it")         \
  FIELD(double, gripper_time_s, 0.8, Positive(), "gripper(): time given to the fingers to move and settle")            \
  FIELD(double, holding_margin_m, 0.004, Positive(), "closed on an object: the gap stays this far above closed_width_m") \
  FIELD(double, home_speed_rad_per_s, 1.0, Positive(), "home(): peak joint speed of the minimum-jerk move")            \
  FIELD(double, home_acceleration_rad_per_s2, 1.0, Positive(), "home(): peak joint acceleration")                     \
  FIELD(double, max_trajectory_s, 600.0, Positive(), "longer trajectories are refused (bounded loops)")                \
  FIELD(bool, record_trace, false, Any(), "keep every step's reference and joints (see trace())")

/// Options of a SimBackend.
struct SimBackendConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_SIM_BACKEND_CONFIG_FIELDS)
};

/// One physics step of an execution, when SimBackendConfig::record_trace is on.
struct TraceSample {
  double t_s = 0;             ///< time since the start of the execution
  control::JointVector q_reference;      ///< the controller's reference
  control::JointVector q;                ///< the arm's joints after the step
};

/// Produces the Kinect frame of the world's current state (the renderer; see sim/ renderer headers).
using SenseFunction = std::function<perception::DepthFrame(SimWorld& world)>;

/// A SenseFunction capturing with `kinect` (bound to the world's model; must outlive the backend):
/// mj_forward, then SyntheticKinect::Capture.
SenseFunction KinectSense(SyntheticKinect* kinect);

/// The simulator behind the control interface. Holds a non-owning pointer to the world, which must
/// outlive it; the world's state may be read (ground truth) but not changed by others meanwhile.
/// A physics blow-up (SimWorld's status not ok: NaN or huge accelerations) during execute(),
/// gripper() or home() throws control::BackendFailure, as the interface promises.
class SimBackend : public control::Backend {
 public:
  /// `sense` renders a frame; if empty, sense() throws Error (motion-only use, e.g. tests).
  explicit SimBackend(SimWorld* world, SimBackendConfig config = {}, SenseFunction sense = {});

  perception::DepthFrame sense() override;
  control::JointVector joints() override;
  control::ExecutionReport execute(const control::JointTrajectory& trajectory) override;
  control::GripperReport gripper(control::GripperCommand command) override;
  control::ExecutionReport home() override;

  /// The world (ground truth for tests and metrics).
  SimWorld& world() { return *world_; }
  /// Steps of the last execute()/home() when record_trace is on.
  const std::vector<TraceSample>& trace() const { return trace_; }
  /// Simulated and wall-clock seconds spent stepping since construction (real-time factor = ratio).
  double simulated_s() const { return simulated_s_; }
  double wall_s() const { return wall_s_; }

 private:
  SimWorld* world_;
  SimBackendConfig config_;
  SenseFunction sense_;
  std::vector<TraceSample> trace_;
  double simulated_s_ = 0;
  double wall_s_ = 0;
};


}  // namespace declutter::sim
