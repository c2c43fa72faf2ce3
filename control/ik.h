#pragma once
/// @file
/// Inverse kinematics of the full 6-D TCP pose on the 7-DoF WAM: damped least squares
/// (Levenberg-Marquardt, Marquardt 1963 / Wampler 1986) with joint limits enforced by clamping and
/// by freezing joints that a step would push through a limit, started from the seed and then from
/// seeded random restarts (the TRAC-IK idea of restarting a Newton solver, Beeson & Ames 2015).
///
/// The first attempt starts at the seed, so along a densely sampled path the solution is the one
/// nearest the seed (minimum-norm steps); restarts are drawn from a `declutter::Rng` seeded by the
/// config, so the same call gives the same answer.

#include <Eigen/Geometry>

#include <cstdint>
#include <string>

#include "common/config_fields.h"
#include "control/kinematics.h"

namespace declutter::control {

/// The fields of IkConfig (common/config_fields.h).
#define DECLUTTER_IK_CONFIG_FIELDS(FIELD)                                                                              \
  FIELD(double, position_tolerance_m, 1e-5, Positive(), "largest accepted TCP position error")                         \
  FIELD(double, orientation_tolerance_rad, 1e-5, Positive(),                                                           \
        "largest accepted TCP orientation error (rotation angle)")                                                     \
  FIELD(int, max_iterations, 60, InRange(1, 100000), "iterations per attempt (seed or restart)")                       \
  FIELD(int, max_attempts, 200, InRange(1, 1000000), "attempts: the seed first, then random restarts")                 \
  FIELD(double, timeout_s, 0.0, NonNegative(), "wall-clock budget over all attempts; 0 = none (deterministic)")        \
  FIELD(double, initial_damping, 1e-4, Positive(), "Levenberg-Marquardt lambda at the start of an attempt")            \
  FIELD(double, max_step_rad, 0.4, Positive(), "largest joint-space step norm per iteration")                          \
  FIELD(std::uint64_t, restart_seed, 7, Any(), "seed of the restart generator")                                        \
  FIELD(bool, seed_only, false, Any(), "true: no restarts (only the seed's basin; for path following)")

/// Parameters of `SolveIk` (JSON "ik" of a motion config).
struct IkConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_IK_CONFIG_FIELDS)
};

/// Outcome of `SolveIk`.
enum class IkStatus {
  kSolved,        ///< within both tolerances, inside the joint limits
  kNotConverged,  ///< every attempt ended without reaching the tolerance
  kTimeout,       ///< `timeout_s` ran out first
};

/// Name of a status ("solved", "not_converged", "timeout").
const char* ToString(IkStatus status);

/// Result of `SolveIk`.
struct IkResult {
  IkStatus status = IkStatus::kNotConverged;
  JointVector q = JointVector::Zero();  ///< the solution (or the best attempt when not solved), within limits
  double position_error_m = 0.0;        ///< TCP position error of q
  double orientation_error_rad = 0.0;   ///< TCP orientation error of q
  int attempts = 0;                     ///< attempts made (1 = solved from the seed)
  int iterations = 0;                   ///< iterations over all attempts

  bool solved() const { return status == IkStatus::kSolved; }
};

/// Solves FK(q) = X_BG for q within `kin.limits()`, starting at `seed` (clamped into the limits).
/// Throws BadInput on an invalid config.
IkResult SolveIk(const Kinematics& kin, const Eigen::Isometry3d& X_BG, const JointVector& seed,
                 const IkConfig& config = {});

/// As `SolveIk`, but within `limits` instead of `kin.limits()` (e.g. wider ones, to tell a pose that is
/// unreachable from one that is reachable only beyond the limits). Restarts are drawn within `limits`.
IkResult SolveIkWithin(const Kinematics& kin, const JointLimits& limits, const Eigen::Isometry3d& X_BG,
                       const JointVector& seed, const IkConfig& config = {});

}  // namespace declutter::control
