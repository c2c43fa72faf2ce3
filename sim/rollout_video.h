#pragma once
/// @file
/// The rollout video's two halves on the simulator's side: a trace of the simulated state sampled at
/// a fixed rate of simulated time while an episode runs (`StateTrace`, fed by
/// `SimWorld::set_step_observer`), and a third-person view of the arm, the gripper, the table and the
/// bin rendered from such a sample (`RolloutRenderer`, its own OSMesa context and mjData, so the
/// physics is never touched).

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "common/png_io.h"
#include "perception/depth_frame.h"
#include "sim/offscreen_renderer.h"

namespace declutter::sim {

/// One sample of the simulated state.
struct StateSample {
  double t_s = 0;            ///< simulated time (mjData::time) [s]
  std::vector<double> qpos;  ///< every joint position (model nq)
};

/// Samples qpos every `1 / rate_hz` seconds of simulated time. Pass `Observer()` to
/// SimWorld::set_step_observer; `Take()` hands over the samples collected since the last call.
class StateTrace {
 public:
  /// Samples states of `model` (read for its nq only) at `rate_hz` > 0 (throws BadInput otherwise).
  StateTrace(const mjModel* model, double rate_hz);
  /// Keeps a sample when the simulated time has reached the next sample time (the first call
  /// always keeps one).
  void Observe(const mjData& data);
  /// The samples since the last Take, oldest first.
  std::vector<StateSample> Take();
  /// Samples kept so far in all.
  long count() const { return count_; }
  double rate_hz() const { return rate_hz_; }

 private:
  int nq_;
  double rate_hz_;
  double next_t_s_ = -1;
  long count_ = 0;
  std::vector<StateSample> pending_;
};

/// Where the third-person camera stands: it looks from `eye_B` at `target_B` (z up), with a
/// vertical field of view `fovy_deg`.
struct ThirdPersonView {
  Eigen::Vector3d eye_B{1.6, 0.95, 1.05};      ///< camera position in B [m]: in front of the table, to the robot's left
  Eigen::Vector3d target_B{0.38, -0.22, 0.0};  ///< the point it looks at [m]: between the table and the bin
  double fovy_deg = 48.0;                      ///< vertical field of view [deg]
  int width = 480;                             ///< image size [px] (within the model's off-screen buffer; software
  int height = 360;                            ///< rendering costs about linearly in the pixels)
  bool shadows = false;                        ///< the lights' shadows (a second render pass per light)
};

/// The optical frame X_BC (x right, y down, z forward) of a camera at `eye_B` looking at `target_B`
/// with z of B up in the image.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye_B, const Eigen::Vector3d& target_B);

/// Renders third-person views of samples of one model. Not copyable.
class RolloutRenderer {
 public:
  /// `model` must outlive the renderer. Throws BadInput for a view larger than the off-screen buffer.
  RolloutRenderer(const mjModel* model, const ThirdPersonView& view = {});
  ~RolloutRenderer();
  RolloutRenderer(const RolloutRenderer&) = delete;
  RolloutRenderer& operator=(const RolloutRenderer&) = delete;

  /// The view of the state `qpos` (size nq; throws BadInput otherwise) into `*image` (view size).
  void Render(const std::vector<double>& qpos, RgbImage* image);
  const ThirdPersonView& view() const { return view_; }

 private:
  const mjModel* model_;
  ThirdPersonView view_;
  perception::CameraIntrinsics K_;
  Eigen::Isometry3d X_BC_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  mjData* data_ = nullptr;
};

}  // namespace declutter::sim
