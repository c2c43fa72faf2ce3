#include "sim/sim_backend.h"

#include "control/time_parameterization.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "common/error.h"

namespace declutter::sim {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

SenseFunction KinectSense(SyntheticKinect* kinect) {
  DECLUTTER_THROW_UNLESS(kinect != nullptr, "KinectSense: kinect must not be null");
  return [kinect](SimWorld& world) {
    world.Forward();
    return kinect->Capture(world.data());
  };
}

SimBackend::SimBackend(SimWorld* world, SimBackendConfig config, SenseFunction sense)
    : world_(world), config_(config), sense_(std::move(sense)) {
  DECLUTTER_THROW_UNLESS(world != nullptr, "SimBackend: world must not be null");
  ValidateConfig(config_, "SimBackendConfig");
}

control::JointVector SimBackend::joints() { return world_->ArmPositions(); }

control::ExecutionReport SimBackend::execute(const control::JointTrajectory& traj) {
  control::ExecutionReport report;
  trace_.clear();
  DECLUTTER_THROW_UNLESS(!traj.empty() && traj.position.size() == traj.size() && traj.velocity.size() == traj.size(),
                         "SimBackend::execute: malformed trajectory", traj.size(), traj.position.size(),
                         traj.velocity.size());
  if (!(traj.duration_s() <= config_.max_trajectory_s)) {
    report.message = "trajectory longer than max_trajectory_s";
    return report;
  }
  const control::JointVector q0 = world_->ArmPositions();
  const double start_err = (traj.position.front() - q0).cwiseAbs().maxCoeff();
  if (start_err > config_.start_tolerance_rad) {
    std::ostringstream os;
    os << "trajectory starts " << start_err << " rad away from the current joints (tolerance "
       << config_.start_tolerance_rad << ")";
    report.message = os.str();
    return report;
  }
  // A physics blow-up is not a failed motion but a backend that cannot go on (control/backend.h).
  if (world_->status() != SimStatus::kOk)
    throw control::BackendFailure("SimBackend::execute: simulation unstable: " + world_->status_message());
  const double dt = world_->model()->opt.timestep;
  const auto wall0 = Clock::now();
  const double t_end = traj.duration_s();
  const int n_traj = static_cast<int>(std::ceil(t_end / dt));
  const int n_settle = static_cast<int>(std::ceil(config_.settle_max_s / dt));
  control::JointVector q_ref, qd_ref;
  double max_err = 0;
  int steps = 0;
  for (int k = 1; k <= n_traj + n_settle; ++k) {
    const double t = k * dt;
    control::TrajectoryReference(traj, t, &q_ref, &qd_ref);
    world_->SetArmTarget(q_ref, qd_ref);
    const SimStatus st = world_->Step(1);
    ++steps;
    const control::JointVector q = world_->ArmPositions();
    const double err = (q_ref - q).cwiseAbs().maxCoeff();
    if (config_.record_trace) trace_.push_back({t, q_ref, q});
    if (st != SimStatus::kOk) {
      simulated_s_ += steps * dt;
      wall_s_ += std::chrono::duration<double>(Clock::now() - wall0).count();
      throw control::BackendFailure("SimBackend::execute: simulation unstable at t = " + std::to_string(t) +
                                    " s of the trajectory: " + world_->status_message());
    }
    if (k <= n_traj) {
      max_err = std::max(max_err, err);
    } else if (err <= config_.reached_tolerance_rad && world_->ArmVelocities().cwiseAbs().maxCoeff() < 0.05) {
      break;  // settled at the last sample
    }
  }
  simulated_s_ += steps * dt;
  wall_s_ += std::chrono::duration<double>(Clock::now() - wall0).count();
  const double final_err = (traj.position.back() - world_->ArmPositions()).cwiseAbs().maxCoeff();
  report.max_tracking_error_rad = max_err;
  report.duration_s = steps * dt;
  report.reached = report.message.empty() && final_err <= config_.reached_tolerance_rad;
  if (!report.reached && report.message.empty()) {
    std::ostringstream os;
    os << "final joint error " << final_err << " rad above the tolerance " << config_.reached_tolerance_rad;
    report.message = os.str();
  }
  return report;
}

control::GripperReport SimBackend::gripper(control::GripperCommand command) {
  control::GripperReport report;
  if (command == control::GripperCommand::kOpen) {
    world_->OpenGripper();
  } else {
    world_->CloseGripper();
  }
  const double dt = world_->model()->opt.timestep;
  const int n = static_cast<int>(std::ceil(config_.gripper_time_s / dt));
  const auto wall0 = Clock::now();
  const SimStatus st = world_->Step(n);  // the arm holds its current reference meanwhile
  simulated_s_ += n * dt;
  wall_s_ += std::chrono::duration<double>(Clock::now() - wall0).count();
  report.opening_m = world_->GripperOpening();
  report.holding = command == control::GripperCommand::kClose &&
                   report.opening_m > world_->gripper().closed_width_m + config_.holding_margin_m;
  if (st != SimStatus::kOk)
    throw control::BackendFailure("SimBackend::gripper: simulation unstable: " + world_->status_message());
  return report;
}

control::ExecutionReport SimBackend::home() {
  control::JointVector home;
  for (int i = 0; i < control::kNumJoints; ++i) home[i] = world_->scene().world.home_q_rad[i];
  return execute(control::MinimumJerkMove(world_->ArmPositions(), home, config_.home_speed_rad_per_s,
                                          config_.home_acceleration_rad_per_s2));
}

perception::DepthFrame SimBackend::sense() {
  if (!sense_) throw Error("SimBackend::sense: this backend was built without a renderer");
  control::JointVector home;
  for (int i = 0; i < control::kNumJoints; ++i) home[i] = world_->scene().world.home_q_rad[i];
  if ((world_->ArmPositions() - home).cwiseAbs().maxCoeff() > config_.reached_tolerance_rad) {
    const control::ExecutionReport r = this->home();
    if (!r.reached) throw control::BackendFailure("SimBackend::sense: could not bring the arm home: " + r.message);
  }
  return sense_(*world_);
}

}  // namespace declutter::sim
