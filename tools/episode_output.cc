#include "tools/episode_output.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "common/canvas.h"
#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/json_reader.h"
#include "common/process.h"
#include "common/video_encoder.h"
#include "perception/segmentation_report.h"
#include "planning/gripper_model.h"
#include "planning/state_drawing.h"
#include "sim/rollout_video.h"

namespace declutter::tools {

void MakeDirectories(const std::string& path) {
  std::string partial;
  for (std::size_t i = 0; i <= path.size(); ++i) {
    if (i == path.size() || path[i] == '/') {
      if (!partial.empty() && mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST)
        throw OutputError(partial + ": cannot create directory (" + std::strerror(errno) + ")");
    }
    if (i < path.size()) partial += path[i];
  }
}

namespace {

using Clock = std::chrono::steady_clock;

constexpr Color kInk{25, 25, 25};
constexpr Color kMuted{110, 110, 110};
constexpr Color kHighlight{200, 0, 190};
constexpr Color kDisturbed{230, 100, 0};
constexpr Color kGood{30, 140, 60};
constexpr Color kBad{200, 30, 30};
constexpr Color kHeaderBg{244, 244, 246};

std::string StepName(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "step_%03d", index);
  return buf;
}

std::string Join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : sep) + p;
  return s;
}

// Names (tracked, "o<id>") of the objects the step's action disturbed: the ground truth names them by
// scene id, so each is matched to the perceived object nearest to where the truth had it before the
// action (the previous step's truth_after, or the scene at the start).
std::vector<std::pair<std::string, int>> DisturbedNames(const control::EpisodeRecord& record,
                                                         const perception::TabletopScene& scene) {
  std::vector<std::pair<std::string, int>> out;
  if (record.steps.empty()) return out;
  const nlohmann::json& sj = record.steps.back();
  if (!sj.contains("disturbed") || !sj["disturbed"].is_array()) return out;
  nlohmann::json before = nlohmann::json::array();
  if (record.steps.size() >= 2 && record.steps[record.steps.size() - 2].contains("truth_after")) {
    before = record.steps[record.steps.size() - 2]["truth_after"];
  } else if (record.header.contains("scene") && record.header["scene"].contains("objects")) {
    before = record.header["scene"]["objects"];
  }
  for (const auto& d : sj["disturbed"]) {
    const int true_id = d.value("id", -1);
    Eigen::Vector2d p(std::numeric_limits<double>::quiet_NaN(), 0);
    for (const auto& o : before)
      if (o.value("id", -2) == true_id && o.contains("position_m") && o["position_m"].size() >= 2)
        p = Eigen::Vector2d(o["position_m"][0].get<double>(), o["position_m"][1].get<double>());
    double best = 0.08;
    int tracked = -1;
    if (std::isfinite(p.x())) {
      for (const auto& so : scene.objects) {
        const double dist = (so.centroid_B.head<2>() - p).norm();
        if (dist < best) best = dist, tracked = so.id.value();
      }
    }
    out.push_back({tracked >= 0 ? "o" + std::to_string(tracked) : "object " + std::to_string(true_id) + " (truth)", tracked});
  }
  return out;
}

}  // namespace

struct EpisodeWriter::VideoJob {
  std::vector<sim::StateSample> samples;
  std::string caption;
  std::shared_ptr<const RgbImage> inset;
};

EpisodeWriter::EpisodeWriter(EpisodeOutputOptions options) : options_(std::move(options)) {
  MakeDirectories(options_.dir);
  if (options_.video) video_note_ = "no video: this backend has no simulation trace";
}

EpisodeWriter::~EpisodeWriter() { StopVideoThread(); }

void EpisodeWriter::AttachVideo(const mjModel* model, sim::StateTrace* trace) {
  if (!options_.video) return;
  if (!FindProgram("ffmpeg")) {
    video_note_ = "no video: ffmpeg is not installed (tools/setup.sh installs it)";
    return;
  }
  const sim::ThirdPersonView view;
  video_width_ = view.width;
  video_height_ = view.height;
  VideoEncoderConfig vc;
  vc.fps = options_.video_fps;
  encoder_ = std::make_unique<VideoEncoder>(options_.dir + "/episode.mp4", video_width_, video_height_, vc,
                                            options_.dir + "/ffmpeg.log");
  trace_ = trace;
  video_note_.clear();
  video_thread_ = std::thread([this, model] { VideoThread(model); });
}

void EpisodeWriter::VideoFrames(const std::string& caption) {
  if (!encoder_ || !trace_ || !video_thread_.joinable()) return;
  auto job = std::make_unique<VideoJob>();
  job->samples = trace_->Take();
  job->caption = caption;
  job->inset = inset_;
  {
    std::lock_guard<std::mutex> lock(video_mutex_);
    video_jobs_.push_back(std::move(job));
  }
  video_cv_.notify_one();
}

void EpisodeWriter::StopVideoThread() {
  if (!video_thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(video_mutex_);
    video_stop_ = true;
  }
  video_cv_.notify_one();
  video_thread_.join();
}

void EpisodeWriter::VideoThread(const mjModel* model) {
  // The renderer's OSMesa context is made here, so it is only ever current in this thread.
  try {
    renderer_ = std::make_unique<sim::RolloutRenderer>(model);
  } catch (const Error& e) {
    std::lock_guard<std::mutex> lock(video_mutex_);
    video_failed_ = true;
    video_note_ = std::string("no video: ") + e.what();
  }
  RgbImage view;
  for (;;) {
    std::unique_ptr<VideoJob> job;
    {
      std::unique_lock<std::mutex> lock(video_mutex_);
      video_cv_.wait(lock, [&] { return video_stop_ || !video_jobs_.empty(); });
      if (video_jobs_.empty()) break;  // stopped and drained
      job = std::move(video_jobs_.front());
      video_jobs_.pop_front();
      if (video_failed_) continue;  // drain without rendering
    }
    try {
      RenderJob(*job, &view);
    } catch (const Error& e) {
      // ffmpeg went away (its log says why): keep the episode, drop the video.
      std::lock_guard<std::mutex> lock(video_mutex_);
      video_failed_ = true;
      video_note_ = std::string("no video: ") + e.what() + " (see " + options_.dir + "/ffmpeg.log)";
    }
  }
  renderer_.reset();
}

void EpisodeWriter::RenderJob(const VideoJob& job, RgbImage* view) {
  const auto t0 = Clock::now();
  const double W = video_width_, H = video_height_;
  constexpr double kIw = 144, kIh = 108;
  // The Kinect inset is one frame per step: scaled once here, then copied 1:1 into every frame.
  RgbImage inset;
  if (job.inset && job.inset->width > 0) {
    Canvas ic = Canvas::Raster(static_cast<int>(kIw), static_cast<int>(kIh));
    ic.Image(*job.inset, 0, 0, job.inset->width, job.inset->height, 0, 0, kIw, kIh);
    inset = ic.ToRgbImage();
  }
  for (const auto& s : job.samples) {
    if (video_sim_t0_s_ < 0) video_sim_t0_s_ = s.t_s;
    video_sim_t1_s_ = s.t_s;
    const auto tr = Clock::now();
    renderer_->Render(s.qpos, view);
    const auto tc = Clock::now();
    video_stage_s_[0] += std::chrono::duration<double>(tc - tr).count();
    Canvas c = Canvas::Raster(static_cast<int>(W), static_cast<int>(H));
    c.Image(*view, 0, 0, view->width, view->height, 0, 0, W, H);
    if (inset.width > 0) {
      const double ix = W - kIw - 6, iy = 6;
      const Color white = colors::kWhite;
      c.Rect(ix - 2, iy - 2, kIw + 4, kIh + 4, &white, nullptr);
      c.Image(inset, 0, 0, inset.width, inset.height, ix, iy, kIw, kIh);
      c.Text(ix + 4, iy + 2, "Kinect", 11, colors::kWhite, TextAlign::kLeft, true);
    }
    const Color black = colors::kBlack;
    c.Rect(0, H - 28, W, 28, &black, nullptr, 1.0, 0.62);
    c.Text(8, H - 26, job.caption, 14, colors::kWhite, TextAlign::kLeft, true);
    char t[32];
    std::snprintf(t, sizeof t, "t = %.1f s", s.t_s);
    c.Text(W - 8, H - 25, t, 12, colors::kWhite, TextAlign::kRight);
    const RgbImage frame = c.ToRgbImage();
    const auto te = Clock::now();
    video_stage_s_[1] += std::chrono::duration<double>(te - tc).count();
    encoder_->Add(frame);
    video_stage_s_[2] += std::chrono::duration<double>(Clock::now() - te).count();
  }
  video_render_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
}

namespace {

// The tile header's verdict on a step, with its colour: execution failed, in the bin or not, pushed,
// no plan; empty when there is nothing to say.
std::pair<std::string, Color> StepOutcome(const nlohmann::json& sj, const control::StepArtifacts& a) {
  const bool acted = sj.contains("action");
  std::string outcome;
  Color outcome_color = kGood;
  if (acted) {
    const auto exec = sj.value("execution", nlohmann::json::object());
    if (!exec.value("completed", true)) {
      outcome = "execution failed", outcome_color = kBad;
    } else if (sj.contains("grasp_succeeded") && sj["grasp_succeeded"].is_boolean()) {
      const bool ok = sj["grasp_succeeded"].get<bool>();
      outcome = ok ? "in the bin" : "not in the bin", outcome_color = ok ? kGood : kBad;
    } else if (a.chosen_action.rfind("(push", 0) == 0) {
      outcome = "pushed";
    }
  } else if (sj.contains("no_plan")) {
    outcome = "no plan for " + std::to_string(a.scene ? a.scene->objects.size() : 0) + " objects left";
    outcome_color = kBad;
  }
  return {outcome, outcome_color};
}

// Beside the top view, from (cx, py), `cwidth` wide: what blocks what (as many lines as fit above the
// plan), then the plan at the panel's foot.
void DrawBlockedAndPlan(const nlohmann::json& sj, const control::StepArtifacts& a, double cx, double py, double cwidth,
                        Canvas* canvas) {
  using L = TileLayout;
  Canvas& c = *canvas;
  double cy = py;
  const auto blocked = a.state ? planning::BlockedActions(*a.state) : std::vector<planning::BlockedAction>{};
  c.Text(cx, cy, blocked.empty() ? "nothing blocked" : "blocked (by)", 13, kInk, TextAlign::kLeft, true);
  cy += Canvas::LineHeight(13) + 2;
  const double line = Canvas::LineHeight(12);
  const double plan_space = 3 * line + 8;
  std::size_t shown = 0;
  for (const auto& b : blocked) {
    if (cy + 2 * line > py + L::kPanelHeight - plan_space) break;
    int id = -1;
    if (b.object.size() > 1) id = std::atoi(b.object.c_str() + 1);
    const Color swatch = IdColor(id);
    c.Rect(cx, cy + 4, 9, 9, &swatch, nullptr);
    const std::string what = b.action == "grasp" ? "grasp" : "push " + b.action.substr(3);
    c.Text(cx + 13, cy, b.object + " " + what + ": " + Join(b.blockers, ", "), 12, kBad);
    cy += line;
    ++shown;
  }
  if (shown < blocked.size()) {
    c.Text(cx, cy, "... and " + std::to_string(blocked.size() - shown) + " more", 12, kMuted);
    cy += line;
  }
  if (sj.contains("plan") && sj["plan"].is_array() && !sj["plan"].empty()) {
    std::vector<std::string> plan;
    for (const auto& s : sj["plan"]) plan.push_back(s.get<std::string>());
    c.WrappedText(cx, py + L::kPanelHeight - plan_space + 4, cwidth, "plan: " + Join(plan, " "), 11, kMuted);
  }
}

}  // namespace

void EpisodeWriter::DrawTile(const control::EpisodeRecord& record, const control::StepArtifacts& a, int index) {
  using L = TileLayout;
  static const planning::GripperModel gripper(DefaultGripperDimensions());
  const nlohmann::json sj = record.steps.empty() ? nlohmann::json::object() : record.steps.back();
  Canvas c = Canvas::Raster(L::kWidth, L::kHeight);
  c.Rect(0, 0, L::kWidth, L::kHeader, &kHeaderBg, nullptr);
  // Header: the step, the chosen action (and its rung), what it did.
  double hx = 10;
  const std::string step_text = "step " + std::to_string(index);
  c.Text(hx, 8, step_text, 15, kMuted, TextAlign::kLeft, true);
  hx += c.TextWidth(step_text, 15, true) + 12;
  const bool acted = sj.contains("action");
  const std::string action = a.chosen_action.empty() ? "no action" : a.chosen_action;
  c.Text(hx, 8, action, 15, acted ? kHighlight : kBad, TextAlign::kLeft, true);
  hx += c.TextWidth(action, 15, true) + 10;
  if (a.relaxation_rung > 0) {
    const std::string rung = "relaxed, rung " + std::to_string(a.relaxation_rung);
    c.Text(hx, 10, rung, 12, kDisturbed, TextAlign::kLeft, true);
    hx += c.TextWidth(rung, 12, true) + 10;
  }
  const auto [outcome, outcome_color] = StepOutcome(sj, a);
  const auto disturbed = a.scene ? DisturbedNames(record, *a.scene) : std::vector<std::pair<std::string, int>>{};
  disturbed_next_.clear();
  std::vector<std::string> names;
  for (const auto& [name, id] : disturbed) {
    names.push_back(name);
    if (id >= 0) disturbed_next_.push_back(id);
  }
  double rx = L::kWidth - 10;
  if (!names.empty()) {
    const std::string text = "disturbed " + Join(names, ", ");
    c.Text(rx, 10, text, 13, kDisturbed, TextAlign::kRight, true);
    rx -= c.TextWidth(text, 13, true) + 12;
  }
  if (!outcome.empty()) c.Text(rx, 10, outcome, 13, outcome_color, TextAlign::kRight, true);

  // Camera panel and top view.
  const double py = L::kHeader + 6;
  if (a.frame && a.scene) {
    perception::DrawCameraPanel(*a.frame, a.segmentation, *a.scene, &c, 8, py, L::kCameraWidth, L::kPanelHeight);
  } else {
    const Color grey{200, 200, 200};
    c.Rect(8, py, L::kCameraWidth, L::kPanelHeight, &grey, nullptr);
  }
  planning::TopViewOptions top;
  top.highlight_action = a.chosen_action;
  top.disturbed_ids.insert(previous_disturbed_.begin(), previous_disturbed_.end());
  const double tx = 8 + L::kCameraWidth + 8;
  const Color frame_edge{200, 200, 200};
  if (a.scene && a.state) DrawStateTopView(*a.scene, *a.state, gripper, &c, tx, py, L::kTopWidth, L::kPanelHeight, top);
  c.Rect(tx, py, L::kTopWidth, L::kPanelHeight, nullptr, &frame_edge, 1.0);

  // Beside the view: what blocks what, then the plan.
  const double cx = tx + L::kTopWidth + 12;
  DrawBlockedAndPlan(sj, a, cx, py, L::kWidth - cx - 8, &c);
  const RgbImage tile = c.ToRgbImage();
  const std::string name = options_.dir + "/" + StepName(index);
  WritePngRgb(name + "_tile.png", tile);
  sheet_tiles_.push_back(tile);
  // The top view alone, as a vector image (for papers).
  if (a.scene && a.state) {
    Canvas svg = Canvas::Svg(name + "_top.svg", 480, 480);
    top.font_px = 14;
    DrawStateTopView(*a.scene, *a.state, gripper, &svg, 0, 0, 480, 480, top);
    svg.Finish();
  }
  previous_disturbed_ = disturbed_next_;
}

void EpisodeWriter::OnStep(const control::EpisodeRecord& record, const control::StepArtifacts& artifacts) {
  WriteTextFile(options_.dir + "/episode.json", record.ToJson().dump(1) + "\n");
  if (!artifacts.state) return;  // the closing call: nothing new to draw
  const int index = steps_written_++;
  const std::string name = options_.dir + "/" + StepName(index);
  if (!artifacts.problem_pddl.empty()) WriteTextFile(name + ".pddl", artifacts.problem_pddl);
  if (encoder_) {
    if (artifacts.frame && !artifacts.frame->rgb.empty()) {
      auto inset = std::make_shared<RgbImage>(artifacts.frame->intrinsics.width, artifacts.frame->intrinsics.height);
      inset->data = artifacts.frame->rgb;
      inset_ = std::move(inset);
    }
    VideoFrames("step " + std::to_string(index) + ": " + (artifacts.chosen_action.empty() ? "no action" : artifacts.chosen_action));
  }
  if (options_.images) DrawTile(record, artifacts, index);
}

std::string EpisodeWriter::Finish(const control::EpisodeRecord& record) {
  using L = TileLayout;
  WriteTextFile(options_.dir + "/episode.json", record.ToJson().dump(1) + "\n");
  if (options_.images && !sheet_tiles_.empty()) {
    const int head = 86;
    Canvas sheet = Canvas::Raster(L::kWidth, head + static_cast<int>(sheet_tiles_.size()) * (L::kHeight + 6));
    const auto& m = record.metrics;
    std::string title = record.outcome;
    if (m.contains("removed") && m.contains("objects_start"))
      title += ": removed " + std::to_string(m.value("removed", 0)) + " of " + std::to_string(m.value("objects_start", 0)) +
               " objects";
    if (m.contains("actions")) title += " in " + std::to_string(m.value("actions", 0)) + " actions";
    if (m.contains("disturbances")) title += ", " + std::to_string(m.value("disturbances", 0)) + " disturbances";
    std::string scene_name = record.header.contains("scene") ? record.header["scene"].value("name", std::string()) : "";
    sheet.Text(10, 6, (scene_name.empty() ? std::string() : scene_name + " \u2014 ") + title, 18,
               record.outcome == "cleared" ? kGood : kBad, TextAlign::kLeft, true);
    // The legend, once per sheet.
    double lx = 10;
    const double ly = 40;
    auto item = [&](const std::string& text, auto&& symbol) {
      symbol(lx, ly + 8);
      lx += 30;
      sheet.Text(lx, ly, text, 12, kInk);
      lx += sheet.TextWidth(text, 12) + 18;
    };
    const Color free_grasp{30, 150, 60}, blocked{210, 30, 30}, push{50, 90, 210};
    item("free grasp", [&](double x, double y) { sheet.Rect(x, y - 5, 22, 10, nullptr, &free_grasp, 1.5); });
    item("blocked (number = push direction)", [&](double x, double y) { sheet.Line({x, y}, {x + 22, y}, blocked, 2.0); });
    item("free push", [&](double x, double y) { sheet.Arrow({x, y}, {x + 22, y}, push, 1.2, 7); });
    item("chosen action", [&](double x, double y) { sheet.Arrow({x, y}, {x + 22, y}, kHighlight, 3.0, 9); });
    item("disturbed by the last action", [&](double x, double y) {
      sheet.Rect(x, y - 6, 22, 12, nullptr, &kDisturbed, 3.0);
    });
    sheet.Text(10, ly + 22,
               "Each object keeps its colour and id (PDDL name) in both panels and every step; left: the Kinect image "
               "cropped to the table, right: the top view of the symbolic state.",
               11, kMuted);
    for (std::size_t i = 0; i < sheet_tiles_.size(); ++i) {
      const double ty = head + static_cast<double>(i) * (L::kHeight + 6);
      const RgbImage& t = sheet_tiles_[i];
      sheet.Image(t, 0, 0, t.width, t.height, 0, ty, t.width, t.height);
    }
    sheet.WritePng(options_.dir + "/contact_sheet.png");
  }
  if (!options_.video) return "";
  if (!encoder_) return video_note_.empty() ? "no video" : video_note_;
  VideoFrames(record.outcome == "running" ? "end" : record.outcome);
  const auto t0 = Clock::now();
  StopVideoThread();
  if (video_failed_) {
    encoder_.reset();
    return video_note_;
  }
  const long frames = encoder_->frames();
  const ProcessStatus status = encoder_->Finish(120.0);
  const double finish_s = std::chrono::duration<double>(Clock::now() - t0).count();
  encoder_.reset();
  if (!status.Succeeded())
    return "no video: ffmpeg " + status.Describe() + " (see " + options_.dir + "/ffmpeg.log)";
  const nlohmann::json info = {{"file", "episode.mp4"},
                               {"frames", frames},
                               {"fps", options_.video_fps},
                               {"width", video_width_},
                               {"height", video_height_},
                               {"simulated_s", frames > 0 ? video_sim_t1_s_ - video_sim_t0_s_ : 0.0},
                               {"render_encode_wall_s", video_render_s_},
                               {"wait_at_end_s", finish_s},
                               {"render_s", video_stage_s_[0]},
                               {"compose_s", video_stage_s_[1]},
                               {"pipe_s", video_stage_s_[2]}};
  WriteTextFile(options_.dir + "/video.json", info.dump(1) + "\n");
  char note[256];
  std::snprintf(note, sizeof note,
                "video: %s/episode.mp4 (%ld frames at %g fps; %.1f s rendering in its own thread, %.1f s waited for at the end)",
                options_.dir.c_str(), frames, options_.video_fps, video_render_s_, finish_s);
  return note;
}

}  // namespace declutter::tools
