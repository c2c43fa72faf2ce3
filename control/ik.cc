#include "control/ik.h"

#include <Eigen/Cholesky>

#include <chrono>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/rng.h"

namespace declutter::control {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Clock = std::chrono::steady_clock;

struct Attempt {
  JointVector q;
  double pos_err = 0, rot_err = 0;
  int iterations = 0;
  bool solved = false;
};

/// One Levenberg-Marquardt descent from `q0` (within limits).
Attempt Descend(const Kinematics& kin, const JointLimits& lim, const Eigen::Isometry3d& X_BT, const JointVector& q0,
                const IkConfig& c) {
  Attempt a;
  a.q = q0;
  Eigen::Isometry3d X;
  Jacobian J;
  kin.TcpAndJacobian(a.q, &X, &J);
  Vector6d e = PoseError(X, X_BT);
  double err2 = e.squaredNorm();
  double lambda = c.initial_damping;
  for (a.iterations = 0; a.iterations < c.max_iterations; ++a.iterations) {
    a.pos_err = e.head<3>().norm();
    a.rot_err = e.tail<3>().norm();
    if (a.pos_err <= c.position_tolerance_m && a.rot_err <= c.orientation_tolerance_rad) {
      a.solved = true;
      return a;
    }
    // Damped least-squares step; joints that sit on a limit and would be pushed through it are
    // frozen (their column removed) and the step recomputed, at most once per joint.
    Jacobian Jf = J;
    JointVector dq = JointVector::Zero();
    for (int pass = 0; pass <= kNumJoints; ++pass) {
      Eigen::Matrix<double, 6, 6> A = Jf * Jf.transpose();
      A.diagonal().array() += lambda;
      dq = Jf.transpose() * A.ldlt().solve(e);
      bool frozen = false;
      for (int i = 0; i < kNumJoints; ++i) {
        if (Jf.col(i).isZero(0.0)) continue;
        const bool at_lower = a.q[i] <= lim.lower_rad[i] + 1e-12 && dq[i] < 0;
        const bool at_upper = a.q[i] >= lim.upper_rad[i] - 1e-12 && dq[i] > 0;
        if (at_lower || at_upper) {
          Jf.col(i).setZero();
          frozen = true;
        }
      }
      if (!frozen) break;
    }
    const double n = dq.norm();
    if (n > c.max_step_rad) dq *= c.max_step_rad / n;
    const JointVector q_new = lim.Clamp(a.q + dq);
    Eigen::Isometry3d X_new;
    Jacobian J_new;
    kin.TcpAndJacobian(q_new, &X_new, &J_new);
    const Vector6d e_new = PoseError(X_new, X_BT);
    const double err2_new = e_new.squaredNorm();
    if (err2_new < err2) {
      a.q = q_new;
      J = J_new;
      e = e_new;
      err2 = err2_new;
      lambda = std::max(lambda * 0.3, 1e-12);
    } else {
      lambda *= 10.0;
      if (lambda > 1e2) break;  // stalled: no descent direction left (limits or a local minimum)
    }
  }
  a.pos_err = e.head<3>().norm();
  a.rot_err = e.tail<3>().norm();
  a.solved = a.pos_err <= c.position_tolerance_m && a.rot_err <= c.orientation_tolerance_rad;
  return a;
}

}  // namespace

const char* ToString(IkStatus status) {
  switch (status) {
    case IkStatus::kSolved: return "solved";
    case IkStatus::kNotConverged: return "not_converged";
    case IkStatus::kTimeout: return "timeout";
  }
  return "?";
}

IkResult SolveIk(const Kinematics& kin, const Eigen::Isometry3d& X_BG, const JointVector& seed, const IkConfig& config) {
  return SolveIkWithin(kin, kin.limits(), X_BG, seed, config);
}

IkResult SolveIkWithin(const Kinematics& kin, const JointLimits& lim, const Eigen::Isometry3d& X_BG,
                       const JointVector& seed, const IkConfig& config) {
  ValidateConfig(config, "IkConfig");
  DECLUTTER_THROW_UNLESS(seed.allFinite(), "SolveIk: seed must be finite", seed.transpose());
  DECLUTTER_THROW_UNLESS(X_BG.matrix().allFinite(), "SolveIk: target pose must be finite");
  DECLUTTER_THROW_UNLESS((lim.upper_rad.array() > lim.lower_rad.array()).all(), "SolveIk: empty joint limits");
  const Clock::time_point start = Clock::now();
  const bool timed = config.timeout_s > 0;
  const auto budget = std::chrono::duration<double>(config.timeout_s);
  Rng rng(config.restart_seed);

  IkResult result;
  double best = std::numeric_limits<double>::infinity();
  const int attempts = config.seed_only ? 1 : config.max_attempts;
  for (int k = 0; k < attempts; ++k) {
    JointVector q0;
    if (k == 0) {
      q0 = lim.Clamp(seed);
    } else {
      for (int i = 0; i < kNumJoints; ++i) q0[i] = rng.Uniform(lim.lower_rad[i], lim.upper_rad[i]);
    }
    const Attempt a = Descend(kin, lim, X_BG, q0, config);
    result.attempts = k + 1;
    result.iterations += a.iterations;
    const double score = a.pos_err + a.rot_err;
    if (a.solved || score < best) {
      best = score;
      result.q = a.q;
      result.position_error_m = a.pos_err;
      result.orientation_error_rad = a.rot_err;
    }
    if (a.solved) {
      result.status = IkStatus::kSolved;
      return result;
    }
    if (timed && Clock::now() - start > budget) {
      result.status = IkStatus::kTimeout;
      return result;
    }
  }
  result.status = IkStatus::kNotConverged;
  return result;
}

}  // namespace declutter::control
