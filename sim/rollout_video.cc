#include "sim/rollout_video.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace declutter::sim {

StateTrace::StateTrace(const mjModel* model, double rate_hz) : nq_(model ? model->nq : 0), rate_hz_(rate_hz) {
  DECLUTTER_THROW_UNLESS(model != nullptr, "StateTrace: null model");
  DECLUTTER_THROW_UNLESS(rate_hz > 0 && std::isfinite(rate_hz), "StateTrace: rate_hz must be > 0", rate_hz);
}

void StateTrace::Observe(const mjData& data) {
  // Sample times are k / rate on the simulated clock; a sample is kept at the first physics step at
  // or after each (the 2 ms step is far finer than the frame period).
  if (next_t_s_ >= 0 && data.time + 1e-9 < next_t_s_) return;
  const double period = 1.0 / rate_hz_;
  StateSample s;
  s.t_s = data.time;
  s.qpos.assign(data.qpos, data.qpos + nq_);
  pending_.push_back(std::move(s));
  ++count_;
  next_t_s_ = (std::floor(data.time / period + 1e-9) + 1) * period;
}

std::vector<StateSample> StateTrace::Take() {
  std::vector<StateSample> out;
  out.swap(pending_);
  return out;
}

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye_B, const Eigen::Vector3d& target_B) {
  const Eigen::Vector3d z = (target_B - eye_B).normalized();  // forward
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());      // right
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // down
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear().col(0) = x;
  X_BC.linear().col(1) = y;
  X_BC.linear().col(2) = z;
  X_BC.translation() = eye_B;
  return X_BC;
}

RolloutRenderer::RolloutRenderer(const mjModel* model, const ThirdPersonView& view) : model_(model), view_(view) {
  DECLUTTER_THROW_UNLESS(model != nullptr, "RolloutRenderer: null model");
  DECLUTTER_THROW_UNLESS(view.width > 0 && view.height > 0 && view.fovy_deg > 1 && view.fovy_deg < 170, view.width,
                         view.height, view.fovy_deg);
  renderer_ = std::make_unique<OffscreenRenderer>(model);
  DECLUTTER_THROW_UNLESS(view.width <= renderer_->buffer_width() && view.height <= renderer_->buffer_height(),
                         "RolloutRenderer: view larger than the model's off-screen buffer", view.width, view.height,
                         renderer_->buffer_width(), renderer_->buffer_height());
  const double f = 0.5 * view.height / std::tan(0.5 * view.fovy_deg * M_PI / 180.0);
  K_.width = view.width;
  K_.height = view.height;
  K_.fx = K_.fy = f;
  K_.cx = 0.5 * (view.width - 1);
  K_.cy = 0.5 * (view.height - 1);
  X_BC_ = LookAt(view.eye_B, view.target_B);
  data_ = mj_makeData(model);
  if (!data_) throw Error("RolloutRenderer: mj_makeData failed");
}

RolloutRenderer::~RolloutRenderer() {
  if (data_) mj_deleteData(data_);
}

void RolloutRenderer::Render(const std::vector<double>& qpos, RgbImage* image) {
  DECLUTTER_THROW_UNLESS(image != nullptr, "RolloutRenderer::Render: null output");
  DECLUTTER_THROW_UNLESS(static_cast<int>(qpos.size()) == model_->nq, "RolloutRenderer: qpos size", qpos.size(), model_->nq);
  std::copy(qpos.begin(), qpos.end(), data_->qpos);
  mj_kinematics(model_, data_);
  mj_camlight(model_, data_);
  std::vector<std::uint8_t> rgb;
  renderer_->RenderRgb(data_, X_BC_, K_, &rgb, view_.shadows);
  image->width = K_.width;
  image->height = K_.height;
  image->data = std::move(rgb);
}

}  // namespace declutter::sim
