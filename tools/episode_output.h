#pragma once
/// @file
/// Writing an episode directory (`declutter run --out DIR`): episode.json after every step, the PDDL
/// problem of each step, per-step images (tiles of a fixed size, the top view also as SVG), the
/// contact sheet, and the rollout video (episode.mp4: a third-person view rendered from the trace of
/// simulated states, with the step's action as a caption and the Kinect view as an inset).

#include <mujoco/mujoco.h>

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/canvas.h"
#include "common/png_io.h"
#include "control/executor.h"

namespace declutter {
class VideoEncoder;
namespace sim {
class RolloutRenderer;
class StateTrace;
}  // namespace sim
}  // namespace declutter

namespace declutter::tools {

/// Options of the episode writer.
struct EpisodeOutputOptions {
  std::string dir;          ///< output directory (created)
  bool images = false;      ///< per-step tiles, camera panels, top views (PNG and SVG) + contact sheet
  bool video = false;       ///< episode.mp4 from the simulation trace (needs ffmpeg; see AttachVideo)
  double video_fps = 10.0;  ///< frames per second of simulated time (and of the video: it plays in real time)
};

/// The size of a step tile and its panels [px] (every tile of every episode has this size).
struct TileLayout {
  static constexpr int kWidth = 960;
  static constexpr int kHeight = 330;
  static constexpr int kHeader = 36;      ///< the step / action / outcome band
  static constexpr int kCameraWidth = 400;
  static constexpr int kPanelHeight = 284;
  static constexpr int kTopWidth = 284;   ///< the top view is square
};

/// Writes an episode's files as it runs. Call `OnStep` from the executor's on_step and `Finish` at
/// the end; episode.json is rewritten atomically after every step, so it is always readable.
class EpisodeWriter {
 public:
  explicit EpisodeWriter(EpisodeOutputOptions options);
  ~EpisodeWriter();

  /// Records the video from `trace` (sampled at options.video_fps, fed by the world's step observer)
  /// of `model`'s states. Without ffmpeg on PATH there is no video and Finish says why. Call before
  /// the first step.
  void AttachVideo(const mjModel* model, sim::StateTrace* trace);

  void OnStep(const control::EpisodeRecord& record, const control::StepArtifacts& artifacts);
  /// Writes the final record, the contact sheet and the video. Returns a note about the video
  /// ("" if not asked for, else where it went or why there is none).
  std::string Finish(const control::EpisodeRecord& record);

 private:
  void DrawTile(const control::EpisodeRecord& record, const control::StepArtifacts& artifacts, int index);
  /// Hands the trace's samples since the last call, with their caption and the current Kinect inset,
  /// to the video thread.
  void VideoFrames(const std::string& caption);
  struct VideoJob;
  void VideoThread(const mjModel* model);
  void RenderJob(const VideoJob& job, RgbImage* view);
  void StopVideoThread();

  EpisodeOutputOptions options_;
  int steps_written_ = 0;
  std::vector<RgbImage> sheet_tiles_;  ///< one tile per step
  std::vector<int> disturbed_next_;    ///< tracked ids this step's action disturbed
  std::vector<int> previous_disturbed_;  ///< ... and the previous step's (outlined in this tile's top view)
  // Video.
  std::string video_note_;             ///< why there is no video ("" while recording)
  sim::StateTrace* trace_ = nullptr;
  std::unique_ptr<sim::RolloutRenderer> renderer_;  ///< made and used by the video thread only
  std::unique_ptr<VideoEncoder> encoder_;           ///< fed by the video thread until it is joined
  std::shared_ptr<const RgbImage> inset_;           ///< the last Kinect frame (RGB), shown in the corner
  // The video thread renders and encodes while the episode goes on (its own OSMesa context and
  // mjData); jobs come in order from OnStep.
  std::thread video_thread_;
  std::mutex video_mutex_;
  std::condition_variable video_cv_;
  std::deque<std::unique_ptr<VideoJob>> video_jobs_;
  bool video_stop_ = false;
  bool video_failed_ = false;
  int video_width_ = 0, video_height_ = 0;
  double video_render_s_ = 0;          ///< wall time spent rendering and encoding frames
  double video_stage_s_[3] = {0, 0, 0};  ///< ... of which rendering, composing, writing to ffmpeg
  double video_sim_t0_s_ = -1, video_sim_t1_s_ = 0;
};

/// Creates `path` and its parents (like mkdir -p); throws Error on failure.
void MakeDirectories(const std::string& path);

}  // namespace declutter::tools
