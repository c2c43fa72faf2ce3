#include "control/motion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/rng.h"

namespace declutter::control {
namespace {

Eigen::Isometry3d Raised(const Eigen::Isometry3d& X, double dz_m) {
  Eigen::Isometry3d Y = X;
  Y.translation().z() += dz_m;
  return Y;
}

Eigen::Isometry3d Shifted(const Eigen::Isometry3d& X, const Eigen::Vector3d& d) {
  Eigen::Isometry3d Y = X;
  Y.translation() += d;
  return Y;
}

std::string Vec(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

/// Limits wide enough to tell "beyond the limits" from "unreachable".
JointLimits WideLimits(const JointLimits& lim) {
  JointLimits w = lim;
  w.lower_rad = JointVector::Constant(-2 * M_PI);
  w.upper_rad = JointVector::Constant(2 * M_PI);
  return w;
}

/// IK failed within the limits: does a solution exist beyond them?
MotionStatus ClassifyIkFailure(const Kinematics& kin, const Eigen::Isometry3d& X, const JointVector& seed,
                               const IkConfig& ik) {
  IkConfig wide = ik;
  wide.timeout_s = 0;
  const IkResult r = SolveIkWithin(kin, WideLimits(kin.limits()), X, seed, wide);
  return r.solved() && !kin.limits().Contains(r.q) ? MotionStatus::kJointLimit : MotionStatus::kIkFailure;
}

/// Partial build state: waypoints of the current trajectory and the finished steps.
struct Builder {
  const Kinematics& kin;
  const WorldSpec& world;
  const MotionConfig& cfg;
  Motion motion;
  JointVector q;  // where the arm is after the steps built so far

  void Gripper(GripperCommand c, const std::string& name) {
    MotionStep s;
    s.kind = MotionStep::Kind::kGripper;
    s.segment = name;
    s.gripper = c;
    motion.steps.push_back(std::move(s));
  }
  void Trajectory(const std::string& name, const std::vector<JointVector>& wp, const std::vector<double>& arc,
                  double cartesian_speed) {
    TimingLimits t = cfg.JointTiming();
    t.cartesian_speed_m_per_s = cartesian_speed;
    MotionStep s;
    s.kind = MotionStep::Kind::kTrajectory;
    s.segment = name;
    s.trajectory = TimeParameterize(wp, cartesian_speed > 0 ? arc : std::vector<double>{}, t);
    motion.steps.push_back(std::move(s));
    q = wp.back();
  }

  /// Joint-space move to q_goal, rejected if the TCP would dip into the table on the way.
  MotionStatus JointMove(const std::string& name, const JointVector& q_goal, MotionResult* fail) {
    const std::vector<JointVector> wp = JointLine(q, q_goal, cfg.joint_move_step_rad);
    for (std::size_t i = 0; i < wp.size(); ++i) {
      const Eigen::Vector3d p = kin.Tcp(wp[i]).translation();
      if (world.table.Contains(p.x(), p.y(), -0.02) && p.z() < world.table.top_z_m + cfg.min_tcp_height_m) {
        fail->status = MotionStatus::kTableCollision;
        fail->segment = name;
        fail->waypoint = static_cast<int>(i);
        fail->reason = "joint move '" + name + "' would sweep the TCP through the table at " + Vec(p);
        return fail->status;
      }
    }
    Trajectory(name, wp, {}, 0.0);
    return MotionStatus::kOk;
  }

  MotionStatus Cartesian(const std::string& name, const Eigen::Isometry3d& X_end, double speed, MotionResult* fail) {
    std::vector<JointVector> wp{q};
    std::vector<double> arc;
    int bad = -1;
    const MotionStatus st = CartesianSegment(kin, q, X_end, cfg, &wp, &arc, &bad);
    if (st != MotionStatus::kOk) {
      fail->status = st;
      fail->segment = name;
      fail->waypoint = bad;
      fail->reason = std::string("Cartesian segment '") + name + "' toward " + Vec(X_end.translation()) + ": " +
                     ToString(st) + " at waypoint " + std::to_string(bad);
      return st;
    }
    Trajectory(name, wp, arc, speed);
    return MotionStatus::kOk;
  }
};

/// Solves the first pose of a motion; candidate c > 0 starts from other seeds, so that a different
/// arm configuration can be tried when the one nearest the current joints leads into a dead end.
bool SolveStart(const Kinematics& kin, const Eigen::Isometry3d& X, const JointVector& q_now, const JointVector& home,
                const MotionConfig& cfg, int c, std::vector<JointVector>* tried, JointVector* q_out) {
  const JointLimits& lim = kin.limits();
  JointVector seed;
  if (c == 0) {
    seed = q_now;
  } else if (c == 1) {
    seed = home;
  } else {
    Rng rng(cfg.ik.restart_seed + 1000 * static_cast<std::uint64_t>(c));
    for (int i = 0; i < kNumJoints; ++i) seed[i] = rng.Uniform(lim.lower_rad[i], lim.upper_rad[i]);
  }
  const IkResult r = SolveIk(kin, X, seed, cfg.ik);
  if (!r.solved()) return false;
  for (const JointVector& t : *tried) {
    if ((t - r.q).cwiseAbs().maxCoeff() < 0.05) return false;  // same configuration as before
  }
  tried->push_back(r.q);
  *q_out = r.q;
  return true;
}

MotionResult Failure(MotionStatus st, const std::string& segment, const std::string& reason) {
  MotionResult r;
  r.status = st;
  r.segment = segment;
  r.reason = reason;
  return r;
}

void CheckPose(const Eigen::Isometry3d& X, const char* what) {
  DECLUTTER_THROW_UNLESS(X.matrix().allFinite(), what);
  const Eigen::Matrix3d R = X.linear();
  DECLUTTER_THROW_UNLESS((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0,
                         what, "rotation is not orthonormal");
}

}  // namespace

Eigen::Isometry3d GraspTarget::X_BP() const {
  Eigen::Isometry3d X = X_BG;
  X.translation() -= pregrasp_distance_m * X_BG.linear().col(2);
  return X;
}

double Motion::trajectory_duration_s() const {
  double t = 0;
  for (const MotionStep& s : steps) {
    if (s.kind == MotionStep::Kind::kTrajectory) t += s.trajectory.duration_s();
  }
  return t;
}

const char* ToString(MotionStatus status) {
  switch (status) {
    case MotionStatus::kOk: return "ok";
    case MotionStatus::kIkFailure: return "ik_failure";
    case MotionStatus::kJointLimit: return "joint_limit";
    case MotionStatus::kDiscontinuity: return "discontinuity";
    case MotionStatus::kTableCollision: return "table_collision";
  }
  return "?";
}

TimingLimits MotionConfig::JointTiming() const {
  TimingLimits t;
  t.velocity_rad_per_s = JointVector::Constant(joint_velocity_rad_per_s);
  t.acceleration_rad_per_s2 = JointVector::Constant(joint_acceleration_rad_per_s2);
  return t;
}

MotionExecution ExecuteMotion(const Motion& motion, Backend* backend) {
  DECLUTTER_THROW_UNLESS(backend != nullptr, "ExecuteMotion: backend must not be null");
  MotionExecution ex;
  for (const MotionStep& s : motion.steps) {
    if (s.kind == MotionStep::Kind::kGripper) {
      const GripperReport g = backend->gripper(s.gripper);
      if (s.gripper == GripperCommand::kClose) {
        ex.held_after_close = g.holding;
        ex.opening_after_close_m = g.opening_m;
      }
      if (!g.message.empty()) {
        ex.failed_segment = s.segment;
        ex.message = g.message;
        return ex;
      }
      continue;
    }
    const ExecutionReport r = backend->execute(s.trajectory);
    ex.duration_s += r.duration_s;
    ex.max_tracking_error_rad = std::max(ex.max_tracking_error_rad, r.max_tracking_error_rad);
    if (!r.reached) {
      ex.failed_segment = s.segment;
      ex.message = r.message;
      return ex;
    }
  }
  ex.completed = true;
  return ex;
}

JointVector HomeJoints(const WorldSpec& world) {
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) q[i] = world.home_q_rad[i];
  return q;
}

namespace {

/// Interpolated pose at fraction s of the segment.
struct SegmentGeometry {
  Eigen::Vector3d p0, p1;
  Eigen::Quaterniond r0, r1;
  double dist = 0;
  Eigen::Isometry3d At(double s) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = r0.slerp(s, r1).toRotationMatrix();
    X.translation() = p0 + s * (p1 - p0);
    return X;
  }
};

/// Solves the piece from fraction s_a (joints q_a) to s_b. A joint change above the continuity
/// threshold is bisected (up to `depth` times): a fast but continuous passage (near a wrist
/// singularity) shrinks with the step and passes; a flip to another branch does not.
MotionStatus SolvePiece(const Kinematics& kin, const SegmentGeometry& g, double s_a, const JointVector& q_a, double s_b,
                        const IkConfig& ik, double max_step_rad, double limit_nudge, int depth,
                        std::vector<JointVector>* waypoints, std::vector<double>* arc_m) {
  const Eigen::Isometry3d X = g.At(s_b);
  // Seed: the previous waypoint nudged away from the joint limits (cubic in the normalised distance
  // from mid-range); the minimum-norm IK step keeps most of the nudge in the null space, so the
  // redundant joint drifts away from its limits along the path instead of running into them.
  const JointLimits& lim = kin.limits();
  const JointVector mid = lim.Middle(), half = 0.5 * (lim.upper_rad - lim.lower_rad);
  const JointVector h = (q_a - mid).cwiseQuotient(half);
  const JointVector seed = lim.Clamp(q_a - limit_nudge * (s_b - s_a) * h.cwiseProduct(h).cwiseProduct(h).cwiseProduct(half));
  const IkResult r = SolveIk(kin, X, seed, ik);
  if (r.solved() && (r.q - q_a).cwiseAbs().maxCoeff() <= max_step_rad) {
    waypoints->push_back(r.q);
    arc_m->push_back(g.dist * (s_b - s_a));
    return MotionStatus::kOk;
  }
  if (depth > 0) {
    const double s_m = 0.5 * (s_a + s_b);
    const MotionStatus first = SolvePiece(kin, g, s_a, q_a, s_m, ik, max_step_rad, limit_nudge, depth - 1, waypoints, arc_m);
    if (first != MotionStatus::kOk) return first;
    return SolvePiece(kin, g, s_m, waypoints->back(), s_b, ik, max_step_rad, limit_nudge, depth - 1, waypoints, arc_m);
  }
  if (!r.solved()) return ClassifyIkFailure(kin, X, q_a, ik);
  return MotionStatus::kDiscontinuity;
}

}  // namespace

MotionStatus CartesianSegment(const Kinematics& kin, const JointVector& q_start, const Eigen::Isometry3d& X_end,
                              const MotionConfig& config, std::vector<JointVector>* waypoints,
                              std::vector<double>* arc_m, int* failed_waypoint) {
  const Eigen::Isometry3d X_start = kin.Tcp(q_start);
  SegmentGeometry g;
  g.p0 = X_start.translation();
  g.p1 = X_end.translation();
  g.r0 = Eigen::Quaterniond(X_start.linear());
  g.r1 = Eigen::Quaterniond(X_end.linear());
  g.dist = (g.p1 - g.p0).norm();
  const double angle = g.r0.angularDistance(g.r1);
  const int n = std::max(1, static_cast<int>(std::ceil(std::max(g.dist / config.cartesian_step_m,
                                                                 angle / config.cartesian_step_rad))));
  IkConfig ik = config.ik;
  ik.seed_only = true;  // follow the seed's branch: restarts would jump to another configuration
  ik.timeout_s = 0;
  ik.max_iterations = std::max(ik.max_iterations, 100);
  JointVector q = q_start;
  for (int k = 1; k <= n; ++k) {
    const MotionStatus st = SolvePiece(kin, g, static_cast<double>(k - 1) / n, q, static_cast<double>(k) / n, ik,
                                       config.max_joint_step_rad, config.limit_nudge * n, config.max_bisections,
                                       waypoints, arc_m);
    if (st != MotionStatus::kOk) {
      *failed_waypoint = k;
      return st;
    }
    q = waypoints->back();
  }
  return MotionStatus::kOk;
}

MotionResult PlanGrasp(const Kinematics& kin, const WorldSpec& world, const GraspTarget& grasp,
                       const JointVector& q_now, const MotionConfig& config) {
  ValidateConfig(config, "MotionConfig");
  CheckPose(grasp.X_BG, "PlanGrasp: grasp.X_BG");
  DECLUTTER_THROW_UNLESS(grasp.pregrasp_distance_m >= 0, "PlanGrasp: pregrasp_distance_m", grasp.pregrasp_distance_m);
  DECLUTTER_THROW_UNLESS(q_now.allFinite(), "PlanGrasp: q_now", q_now.transpose());
  const JointVector home = HomeJoints(world);
  const Eigen::Isometry3d X_P = grasp.X_BP();
  // The joint move ends above the pre-grasp, on the approach line raised vertically: the gripper
  // comes down between the neighbours instead of sweeping through them on a joint-space arc.
  const Eigen::Isometry3d X_A = Raised(X_P, config.grasp_above_m);

  {
    const IkResult r = SolveIk(kin, grasp.X_BG, q_now, config.ik);
    if (!r.solved()) {
      return Failure(ClassifyIkFailure(kin, grasp.X_BG, q_now, config.ik), "grasp",
                     "no IK solution for the grasp pose at " + Vec(grasp.X_BG.translation()));
    }
  }
  MotionResult best;
  int best_stage = -1;
  std::vector<JointVector> tried;
  for (int c = 0; c < config.start_candidates; ++c) {
    // The arm configuration is chosen at the pre-grasp, as the approach needs it; the start of the
    // descent is solved from it, so that the descent ends in (nearly) that configuration.
    JointVector q_pre;
    if (!SolveStart(kin, X_P, q_now, home, config, c, &tried, &q_pre)) {
      if (c == 0) {
        return Failure(ClassifyIkFailure(kin, X_P, q_now, config.ik), "pregrasp",
                       "no IK solution for the pre-grasp pose at " + Vec(X_P.translation()));
      }
      continue;
    }
    JointVector q_above = q_pre;
    if (config.grasp_above_m > 0) {
      const IkResult r = SolveIk(kin, X_A, q_pre, config.ik);
      if (!r.solved()) {
        if (c == 0) {
          return Failure(ClassifyIkFailure(kin, X_A, q_pre, config.ik), "pregrasp",
                         "no IK solution above the pre-grasp, at " + Vec(X_A.translation()));
        }
        continue;
      }
      q_above = r.q;
    }
    Builder b{kin, world, config, {}, q_now};
    MotionResult fail;
    int stage = 0;
    b.Gripper(GripperCommand::kOpen, "open");
    if (b.JointMove("pregrasp", q_above, &fail) == MotionStatus::kOk && ++stage &&
        (config.grasp_above_m == 0 ||
         b.Cartesian("descent", X_P, config.lift_speed_m_per_s, &fail) == MotionStatus::kOk) &&
        b.Cartesian("approach", grasp.X_BG, config.cartesian_speed_m_per_s, &fail) == MotionStatus::kOk && ++stage) {
      b.Gripper(GripperCommand::kClose, "close");
      const Eigen::Isometry3d X_lift = Raised(b.kin.Tcp(b.q), config.lift_height_m);
      if (b.Cartesian("lift", X_lift, config.lift_speed_m_per_s, &fail) == MotionStatus::kOk && ++stage) {
        // Over the bin: TCP pointing down at the drop height; of the yaws tried, the solution nearest
        // the lifted arm.
        const Eigen::Vector3d x_lift = X_lift.linear().col(0);
        const double yaw0 = std::atan2(x_lift.y(), x_lift.x());
        IkResult best_bin;
        double best_dist = std::numeric_limits<double>::infinity();
        for (int k = 0; k < config.bin_yaw_candidates; ++k) {
          const double yaw = yaw0 + 2 * M_PI * k / config.bin_yaw_candidates;
          Eigen::Isometry3d X_bin = Eigen::Isometry3d::Identity();
          X_bin.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                               .toRotationMatrix();
          X_bin.translation() << world.bin.center_m + grasp.drop_offset_m, world.bin.drop_height_m;
          const IkResult r = SolveIk(kin, X_bin, b.q, config.ik);
          if (!r.solved()) continue;
          const double d = (r.q - b.q).cwiseAbs().maxCoeff();
          if (d < best_dist) {
            best_dist = d;
            best_bin = r;
          }
        }
        if (!best_bin.solved()) {
          fail = Failure(MotionStatus::kIkFailure, "bin", "no IK solution over the bin at drop height");
        } else if (b.JointMove("bin", best_bin.q, &fail) == MotionStatus::kOk && ++stage) {
          b.Gripper(GripperCommand::kOpen, "release");
          if (b.JointMove("home", home, &fail) == MotionStatus::kOk) {
            MotionResult ok;
            ok.motion = std::move(b.motion);
            return ok;
          }
        }
      }
    }
    if (stage > best_stage) {
      best_stage = stage;
      best = fail;
    }
  }
  return best;
}

MotionResult PlanPush(const Kinematics& kin, const WorldSpec& world, const PushTarget& push, const JointVector& q_now,
                      const MotionConfig& config) {
  ValidateConfig(config, "MotionConfig");
  CheckPose(push.X_BG_start, "PlanPush: push.X_BG_start");
  DECLUTTER_THROW_UNLESS(push.direction_B.allFinite() && push.direction_B.norm() > 1e-6, "PlanPush: direction_B",
                         push.direction_B.transpose());
  DECLUTTER_THROW_UNLESS(push.push_length_m >= 0 && push.gap_m >= 0, "PlanPush: push_length_m, gap_m",
                         push.push_length_m, push.gap_m);
  DECLUTTER_THROW_UNLESS(q_now.allFinite(), "PlanPush: q_now", q_now.transpose());
  const JointVector home = HomeJoints(world);
  const Eigen::Vector3d dir = push.direction_B.normalized();
  const Eigen::Isometry3d X_S = push.X_BG_start;
  const Eigen::Isometry3d X_A = Raised(X_S, config.push_above_m);
  const Eigen::Isometry3d X_E = Shifted(X_S, dir * (push.push_length_m + push.gap_m));
  const Eigen::Isometry3d X_R = Raised(X_E, config.push_retreat_m);

  // The thesis' push-until-graspable check: the object must be graspable where the push leaves it.
  if (push.future_grasp) {
    CheckPose(push.future_grasp->X_BG, "PlanPush: future_grasp.X_BG");
    const Eigen::Isometry3d X_FP = push.future_grasp->X_BP();
    const IkResult rp = SolveIk(kin, X_FP, home, config.ik);
    if (!rp.solved()) {
      return Failure(ClassifyIkFailure(kin, X_FP, home, config.ik), "future_pregrasp",
                     "no IK solution for the object's pre-grasp after the push at " + Vec(X_FP.translation()));
    }
    const IkResult rg = SolveIk(kin, push.future_grasp->X_BG, rp.q, config.ik);
    if (!rg.solved()) {
      return Failure(ClassifyIkFailure(kin, push.future_grasp->X_BG, rp.q, config.ik), "future_grasp",
                     "no IK solution for the object's grasp after the push at " +
                         Vec(push.future_grasp->X_BG.translation()));
    }
  }
  {
    const IkResult r = SolveIk(kin, X_S, q_now, config.ik);
    if (!r.solved()) {
      return Failure(ClassifyIkFailure(kin, X_S, q_now, config.ik), "push_start",
                     "no IK solution for the push start at " + Vec(X_S.translation()));
    }
    const IkResult e = SolveIk(kin, X_E, r.q, config.ik);
    if (!e.solved()) {
      return Failure(ClassifyIkFailure(kin, X_E, r.q, config.ik), "push_end",
                     "no IK solution for the push end at " + Vec(X_E.translation()));
    }
  }
  MotionResult best;
  int best_stage = -1;
  std::vector<JointVector> tried;
  for (int c = 0; c < config.start_candidates; ++c) {
    JointVector q_above;
    if (!SolveStart(kin, X_A, q_now, home, config, c, &tried, &q_above)) {
      if (c == 0) {
        return Failure(ClassifyIkFailure(kin, X_A, q_now, config.ik), "above_start",
                       "no IK solution above the push start at " + Vec(X_A.translation()));
      }
      continue;
    }
    Builder b{kin, world, config, {}, q_now};
    MotionResult fail;
    int stage = 0;
    b.Gripper(GripperCommand::kClose, "close");
    if (b.JointMove("above_start", q_above, &fail) == MotionStatus::kOk && ++stage &&
        b.Cartesian("descend", X_S, config.lift_speed_m_per_s, &fail) == MotionStatus::kOk && ++stage &&
        b.Cartesian("push", X_E, config.cartesian_speed_m_per_s, &fail) == MotionStatus::kOk && ++stage &&
        b.Cartesian("retreat", X_R, config.lift_speed_m_per_s, &fail) == MotionStatus::kOk && ++stage &&
        b.JointMove("home", home, &fail) == MotionStatus::kOk) {
      MotionResult ok;
      ok.motion = std::move(b.motion);
      return ok;
    }
    if (stage > best_stage) {
      best_stage = stage;
      best = fail;
    }
  }
  return best;
}

}  // namespace declutter::control
