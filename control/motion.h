#pragma once
/// @file
/// Grasp and push motions (docs/architecture.md "Rooms"): the poses of a planned action turned into a sequence
/// of time-parameterised joint trajectories and gripper commands, or the reason why that is
/// impossible (the feasibility oracle of the planner's backtracking, thesis Algorithm 1).
///
/// Grasp (thesis §4.1, without its joint-space hops, docs/facts/thesis-implementation.md E1-E3):
///   open -> joint move to grasp_above_m above the pre-grasp (pregrasp_distance_m back along the
///   approach) -> straight down to the pre-grasp -> straight Cartesian approach -> close -> straight
///   up lift_height_m -> joint move over the bin (TCP at
///   bin.drop_height_m, pointing down) -> open -> joint move home.
/// Push: close -> joint move to push_above_m above the push start -> straight down -> straight push
///   along the direction over push_length_m + gap_m -> straight up push_retreat_m -> joint move home;
///   the object's future pre-grasp and grasp (where the push leaves it) must have IK solutions.
///
/// Cartesian segments are sampled every cartesian_step_m at most and solved by IK seeded with the
/// previous waypoint; consecutive solutions must differ by at most max_joint_step_rad per joint (a
/// larger change is bisected up to max_bisections times before it counts as a discontinuity).

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "common/world_spec.h"
#include "control/backend.h"
#include "control/ik.h"
#include "control/joint_trajectory.h"
#include "control/kinematics.h"
#include "control/time_parameterization.h"

namespace declutter::control {

/// A grasp to execute: where the TCP closes the fingers.
struct GraspTarget {
  Eigen::Isometry3d X_BG = Eigen::Isometry3d::Identity();  ///< TCP pose at the grasp (z = approach)
  double pregrasp_distance_m = 0.10;                        ///< pre-grasp: this far back along the approach
  Eigen::Vector2d drop_offset_m = Eigen::Vector2d::Zero();  ///< release point over the bin: x-y offset from its centre

  /// The pre-grasp pose: X_BG moved back by pregrasp_distance_m along its own z.
  Eigen::Isometry3d X_BP() const;
};

/// A push to execute: the closed fingers start behind the object and move it along a direction.
struct PushTarget {
  Eigen::Isometry3d X_BG_start = Eigen::Isometry3d::Identity();  ///< TCP pose at the push start
  Eigen::Vector3d direction_B = Eigen::Vector3d::UnitX();        ///< push direction in B (normalised by the planner)
  double push_length_m = 0.10;                                   ///< how far the object should move
  double gap_m = 0.03;                                           ///< fingers-to-object gap at the start
  std::optional<GraspTarget> future_grasp;  ///< the object's grasp where the push leaves it (checked by IK)
};

/// The fields of MotionConfig (common/config_fields.h).
#define DECLUTTER_MOTION_CONFIG_FIELDS(FIELD)                                                                          \
  FIELD(double, cartesian_step_m, 0.01, Positive(), "largest TCP step between Cartesian waypoints")                    \
  FIELD(double, cartesian_step_rad, 0.05, Positive(), "largest TCP rotation between Cartesian waypoints")              \
  FIELD(double, max_joint_step_rad, 0.15, Positive(),                                                                  \
        "largest per-joint change between Cartesian waypoints (no flips)")                                             \
  FIELD(double, limit_nudge, 0.03, InRange(0, 0.2),                                                                    \
        "per Cartesian step: seed pulled from the limits by this x h^3 x half-range")                                  \
  FIELD(int, max_bisections, 4, InRange(0, 10), "a too-large joint change is bisected up to this often")               \
  FIELD(double, joint_move_step_rad, 0.05, Positive(), "sampling of joint-space moves")                                \
  FIELD(double, joint_velocity_rad_per_s, 1.0, Positive(), "per-joint speed limit (all joints)")                       \
  FIELD(double, joint_acceleration_rad_per_s2, 1.0, Positive(), "per-joint acceleration limit (all joints)")           \
  FIELD(double, cartesian_speed_m_per_s, 0.05, Positive(), "TCP speed limit during approaches and pushes")             \
  FIELD(double, lift_speed_m_per_s, 0.10, Positive(), "TCP speed limit during lifts, descents and retreats")           \
  FIELD(double, lift_height_m, 0.30, Positive(), "grasp: straight lift after closing")                                 \
  FIELD(double, grasp_above_m, 0.20, InRange(0, 1),                                                                    \
        "grasp: the joint move ends this far above the pre-grasp (0: at it)")                                          \
  FIELD(double, push_above_m, 0.20, Positive(), "push: start this far above the push start")                           \
  FIELD(double, push_retreat_m, 0.20, Positive(), "push: straight retreat up at the end")                              \
  FIELD(int, start_candidates, 8, InRange(1, 100), "IK solutions tried for a motion's first pose")                     \
  FIELD(int, bin_yaw_candidates, 12, InRange(1, 360), "TCP yaws tried over the bin")                                   \
  FIELD(double, min_tcp_height_m, 0.005, Any(), "lowest TCP height over the table during joint moves")                 \
  FIELD(IkConfig, ik, {}, Any(), "IK for the first pose of each motion and the bin pose")

/// Parameters of the motion builders (JSON "motion" of the executor config).
struct MotionConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_MOTION_CONFIG_FIELDS)

  /// The timing limits for joint moves (no Cartesian limit).
  TimingLimits JointTiming() const;
};

/// Why a motion cannot be built.
enum class MotionStatus {
  kOk,             ///< built
  kIkFailure,      ///< a pose has no IK solution (unreachable)
  kJointLimit,     ///< a pose is reachable only outside the joint limits
  kDiscontinuity,  ///< a Cartesian segment would need a joint flip between two waypoints
  kTableCollision, ///< a joint move would sweep the TCP through the table
};

/// Name of a status ("ok", "ik_failure", "joint_limit", "discontinuity", "table_collision").
const char* ToString(MotionStatus status);

/// One step of a motion: a trajectory to execute or a gripper command.
struct MotionStep {
  enum class Kind { kTrajectory, kGripper };
  Kind kind = Kind::kTrajectory;
  std::string segment;                               ///< e.g. "approach", "push", "close"
  JointTrajectory trajectory;                        ///< for kTrajectory; starts where the previous one ended
  GripperCommand gripper = GripperCommand::kOpen;    ///< for kGripper
};

/// A built motion.
struct Motion {
  std::vector<MotionStep> steps;
  /// Sum of the trajectories' durations [s] (gripper steps not counted).
  double trajectory_duration_s() const;
};

/// Result of `PlanGrasp` / `PlanPush`: the motion, or where and why it failed.
struct MotionResult {
  MotionStatus status = MotionStatus::kOk;
  std::string segment;   ///< failing segment ("pregrasp", "approach", "lift", "bin", "home", "future_grasp", ...)
  int waypoint = -1;     ///< failing waypoint index within the segment (-1: the segment's target pose)
  std::string reason;    ///< human-readable explanation, empty on success
  Motion motion;         ///< the steps (empty unless kOk)

  bool ok() const { return status == MotionStatus::kOk; }
};

/// Builds the grasp motion from the arm's current joints `q_now` (throws BadInput on bad arguments).
MotionResult PlanGrasp(const Kinematics& kin, const WorldSpec& world, const GraspTarget& grasp,
                       const JointVector& q_now, const MotionConfig& config = {});

/// Builds the push motion from `q_now`; also checks the future grasp if one is given.
MotionResult PlanPush(const Kinematics& kin, const WorldSpec& world, const PushTarget& push, const JointVector& q_now,
                      const MotionConfig& config = {});

/// What happened when a motion was played on a backend.
struct MotionExecution {
  bool completed = false;                ///< every step ran and every trajectory reached its end
  std::string failed_segment;            ///< the step that failed (empty if completed)
  std::string message;                   ///< the backend's reason (empty if completed)
  double duration_s = 0.0;               ///< total execution time reported by the backend
  double max_tracking_error_rad = 0.0;   ///< largest joint tracking error over all trajectories
  bool held_after_close = false;         ///< the last "close" step reported an object between the fingers
  double opening_after_close_m = 0.0;    ///< finger gap reported by the last "close" step
};

/// Plays `motion` step by step on `backend` (throws only what the backend throws). Stops at the first
/// trajectory that does not reach its end; gripper steps never stop it.
MotionExecution ExecuteMotion(const Motion& motion, Backend* backend);

/// The world's home pose as a joint vector.
JointVector HomeJoints(const WorldSpec& world);

/// Cartesian straight-line segment (position lerp, rotation slerp) from the TCP pose at q_start to
/// X_end, by IK seeded waypoint to waypoint. On success appends the waypoints (q_start excluded) to
/// `*waypoints` and the TCP distance of each piece to `*arc_m`; on failure returns the status and sets
/// `*failed_waypoint`. Exposed for tests and for the executor's own segments.
MotionStatus CartesianSegment(const Kinematics& kin, const JointVector& q_start, const Eigen::Isometry3d& X_end,
                              const MotionConfig& config, std::vector<JointVector>* waypoints,
                              std::vector<double>* arc_m, int* failed_waypoint);

}  // namespace declutter::control
