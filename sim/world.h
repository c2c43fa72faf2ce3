#pragma once
/// @file
/// The MuJoCo world: the WAM (models/wam.xml), the gripper (models/gripper.json), the laboratory
/// (models/world.json: floor, table, bin, Kinect camera) and a scene's objects, compiled once; and
/// `SimWorld`, which steps it under the arm's joint controller.
///
/// Naming contract (the renderer, kinematics and ground truth rely on it):
/// - World frame = B (robot base). Time step 0.002 s.
/// - Arm bodies are the URDF links (base_link, shoulder_yaw_link, ..., wrist_palm_link); hinge joints
///   wam_j1..wam_j7 are qpos[0..6] / qvel[0..6]; site "tool_plate" is the URDF tool_plate frame.
/// - Gripper bodies gripper_palm, gripper_finger_left, gripper_finger_right; slide joints
///   gripper_left (qpos[7]) and gripper_right (qpos[8]). **Finger convention:** each slide's
///   position is how far that finger's inner face has moved outward from the closed position, in
///   metres: 0 = closed (gap closed_width_m), (opening_width_m - closed_width_m) / 2 = fully open.
///   The gap between the fingers is closed_width_m + qpos[7] + qpos[8]. The left finger sits on the
///   +x side of the gripper frame G, the right finger on the -x side.
/// - Site "gripper_tcp": the TCP, centre of the fingertip plane, tcp_from_mount_m along the tool
///   plate's z; its axes are the tool plate's: z = approach (palm to fingertips), x = closing axis.
/// - Actuators: wam_j1_motor..wam_j7_motor (torque motors, gear 1) are ctrl[0..6]; then the finger
///   position servos gripper_left_servo (ctrl[7]) and gripper_right_servo (ctrl[8]), whose ctrl is a
///   slide position target (may be negative: "close" drives past the closed stop to press with the
///   full force limit).
/// - Geoms "floor", "table_top", bin geoms "bin_*"; robot geoms belong to bodies ending in "_link" or
///   starting with "gripper_". Scene object with id K: body, free joint and geom "object_K", after the
///   arm and finger joints in qpos, in the scene's object order.
/// - Camera "kinect" from world.camera (optical axis = camera -z, image up = camera +y) with
///   fovy from the Kinect intrinsics (perception::CameraIntrinsics); offscreen buffer 640 x 480.
/// - Collision groups: robot geoms contype 2 / conaffinity 1 (no self-collision), everything else
///   contype 1 / conaffinity 3.

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "common/gripper_dimensions.h"
#include "common/ids.h"
#include "control/joint_trajectory.h"
#include "sim/scene.h"

namespace declutter::sim {

/// Deleters so mjModel / mjData can live in unique_ptr.
struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using DataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Files the world is built from (defaults: the project's models/).
struct WorldSources {
  std::string wam_mjcf_path;      ///< models/wam.xml; empty = DataPath("models/wam.xml")
  GripperDimensions gripper;      ///< defaults = the compiled-in defaults; see DefaultWorldSources()
};
/// The project's model files: models/wam.xml and models/gripper.json.
WorldSources DefaultWorldSources();

/// The complete MJCF text of the world for `scene` (its objects and scene.world's table, bin and
/// camera). Parses the arm file with tinyxml2; throws BadInput naming the file if it is malformed or
/// lacks the site "tool_plate". Deterministic: the same inputs give the same text.
std::string BuildWorldXml(const Scene& scene, const WorldSources& sources = DefaultWorldSources());

/// Compiles MJCF text (through MuJoCo's virtual file system, nothing is written to disk). Throws
/// Error with MuJoCo's message if it does not compile.
ModelPtr CompileMjcf(const std::string& xml);

/// Seven joint gains, one per WAM joint.
using JointGains = std::array<double, control::kNumJoints>;
/// The fields of ControllerConfig (common/config_fields.h).
#define DECLUTTER_CONTROLLER_CONFIG_FIELDS(FIELD)                                                                      \
  FIELD(JointGains, kp, (JointGains{{900, 2500, 600, 500, 50, 50, 8}}), NonNegative(),                                 \
        "proportional gains [N m/rad], one per joint (libbarrett wam7w.conf)")                                         \
  FIELD(JointGains, kd, (JointGains{{10, 20, 5, 2, 0.5, 0.5, 0.05}}), NonNegative(),                                   \
        "derivative gains [N m s/rad], one per joint (libbarrett wam7w.conf)")                                         \
  FIELD(bool, gravity_compensation, true, Any(), "add qfrc_bias (gravity and Coriolis) to the PD torque")

/// Joint PD + gravity-compensation controller of the arm (issue 2), evaluated every physics step
/// (2 ms = 500 Hz, like libbarrett's loop):
/// `tau = kp (q_d - q) + kd (qd_d - qd) + qfrc_bias`, clipped to the motors' ctrlrange (the URDF
/// effort limits). qfrc_bias is MuJoCo's gravity + Coriolis/centrifugal force at the current state.
struct ControllerConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_CONTROLLER_CONFIG_FIELDS)
};

/// The fields of SimWorldConfig (common/config_fields.h).
#define DECLUTTER_SIM_WORLD_CONFIG_FIELDS(FIELD)                                                                       \
  FIELD(ControllerConfig, controller, {}, Any(), "the arm's joint controller")                                         \
  FIELD(double, max_object_speed_mps, 20.0, Positive(), "an object faster than this marks the state unstable")         \
  FIELD(double, settle_window_s, 0.2, NonNegative(), "Settle: all speeds below the threshold for this long")

/// Options of a SimWorld.
struct SimWorldConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_SIM_WORLD_CONFIG_FIELDS)
};

/// Health of the simulation. Bad states are recorded, never thrown (house rule 4).
enum class SimStatus {
  kOk,         ///< every number finite, nothing absurdly fast
  kUnstable,   ///< a NaN/Inf, a MuJoCo bad-qacc reset, or an object faster than max_object_speed_mps
};

/// Result of SimWorld::Settle.
struct SettleResult {
  bool settled = false;        ///< every object stayed below the speed threshold for settle_window_s
  double time_s = 0.0;         ///< simulated time spent settling
  double max_speed_mps = 0.0;  ///< largest object speed at the end (see SimWorld::ObjectSpeed)
  SimStatus status = SimStatus::kOk;
};

/// One simulated world: the compiled model (built once, read only) and its mutable state.
/// The arm starts at scene.world.home_q_rad at rest, holding it under the controller; the fingers
/// start fully open. Not copyable; movable.
class SimWorld {
 public:
  /// Builds and compiles the world for `scene`. Throws BadInput for bad model files, Error if MuJoCo
  /// rejects the model.
  explicit SimWorld(const Scene& scene, SimWorldConfig config = {}, const WorldSources& sources = DefaultWorldSources());
  ~SimWorld();
  SimWorld(SimWorld&&) noexcept;
  SimWorld& operator=(SimWorld&&) noexcept;

  /// The compiled model (read only).
  const mjModel* model() const { return model_.get(); }
  /// The state. Callers may read it freely; write to it only to place objects (then call Forward()).
  mjData* data() { return data_.get(); }
  const mjData* data() const { return data_.get(); }
  /// The scene the world was built from (object poses as loaded, see CurrentScene()).
  const Scene& scene() const { return scene_; }
  const GripperDimensions& gripper() const { return gripper_; }
  const SimWorldConfig& config() const { return config_; }

  /// Puts the arm at `q` with velocity zero and targets it there; fingers keep their state.
  /// Throws BadInput if q is not finite.
  void ResetArm(const control::JointVector& q);
  /// Sets the controller's reference: joint positions [rad] and velocities [rad/s].
  void SetArmTarget(const control::JointVector& q, const control::JointVector& qd = control::JointVector::Zero());
  /// Current arm joint positions [rad] and velocities [rad/s].
  control::JointVector ArmPositions() const;
  control::JointVector ArmVelocities() const;
  /// The controller's current reference position.
  const control::JointVector& ArmTarget() const { return q_target_; }

  /// Commands the gap between the fingers [m], clamped to [closed_width_m, opening_width_m].
  void SetGripperOpening(double gap_m);
  /// Opens fully.
  void OpenGripper();
  /// Closes: drives both fingers force_limit/kp past the closed stop, so an object between them is
  /// pressed with the servos' full force limit (gripper.json finger_force_limit_n per finger).
  void CloseGripper();
  /// Current gap between the fingers' inner faces [m].
  double GripperOpening() const;

  /// Advances `n` physics steps, running the arm controller before each one. Afterwards the
  /// kinematic fields of data() (xpos, xquat, site_xpos, ...) match qpos. Returns the status, which
  /// stays kUnstable once set (until ResetArm/RestoreScene). n >= 0.
  SimStatus Step(int n);
  /// Steps until every object's speed stays below `speed_threshold_mps` for config.settle_window_s,
  /// or `max_time_s` of simulated time has passed. The arm holds its target meanwhile.
  SettleResult Settle(double max_time_s, double speed_threshold_mps);
  /// Recomputes the kinematics and contacts for the current qpos/qvel (mj_forward).
  void Forward();

  /// Called with the state after every physics step of Step() (and so of Settle()), for recording
  /// (the rollout video's trace). The observer only reads: with or without one, the simulation is
  /// the same bit for bit. An empty function removes it.
  using StepObserver = std::function<void(const mjData& data)>;
  void set_step_observer(StepObserver observer) { step_observer_ = std::move(observer); }

  /// Status of the last steps and a description of the first bad state ("" while kOk).
  SimStatus status() const { return status_; }
  const std::string& status_message() const { return status_message_; }
  /// Simulated time [s].
  double time_s() const;

  /// Number of scene objects and their ids in scene order.
  int num_objects() const { return static_cast<int>(object_body_.size()); }
  /// Pose of object `index` (scene order) in B, read from qpos.
  Eigen::Isometry3d ObjectPose(int index) const;
  /// Speed measure of object `index`: |v| + |omega| r, r = its bounding radius [m/s].
  double ObjectSpeed(int index) const;
  /// The scene with every object's pose replaced by its current pose (orientation normalised).
  Scene CurrentScene() const;
  /// Puts every object back at its pose in `scene` (same objects, same order), at rest.
  void RestoreObjects(const Scene& scene);

  /// Pose of the TCP site (gripper_tcp) and of the tool plate site in B.
  Eigen::Isometry3d X_BTcp() const;
  Eigen::Isometry3d X_BToolPlate() const;

  /// MuJoCo ids (for the renderer and ground truth).
  int object_body_id(int index) const { return object_body_[index]; }
  int object_geom_id(int index) const { return object_geom_[index]; }
  int camera_id() const { return camera_id_; }

 private:
  void CheckState();
  Eigen::Isometry3d SitePose(int site_id) const;

  Scene scene_;
  GripperDimensions gripper_;
  SimWorldConfig config_;
  ModelPtr model_;
  DataPtr data_;
  control::JointVector q_target_ = control::JointVector::Zero();
  control::JointVector qd_target_ = control::JointVector::Zero();
  std::vector<int> object_body_, object_geom_, object_qpos_, object_dof_;
  std::vector<double> object_radius_m_;
  int finger_left_qpos_ = -1, finger_right_qpos_ = -1;
  int tcp_site_ = -1, tool_site_ = -1, camera_id_ = -1;
  int bad_qacc_count_ = 0;
  SimStatus status_ = SimStatus::kOk;
  std::string status_message_;
  StepObserver step_observer_;
};

}  // namespace declutter::sim
