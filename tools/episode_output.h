#pragma once
/// @file
/// Writing an episode directory (`declutter run --out DIR`): episode.json after every step, the PDDL
/// problem of each step, per-step images, the contact sheet and an optional MP4.

#include <string>
#include <vector>

#include "common/png_io.h"
#include "control/executor.h"

namespace declutter::tools {

/// Options of the episode writer.
struct EpisodeOutputOptions {
  std::string dir;        ///< output directory (created)
  bool images = false;    ///< per-step camera and top-view images + contact sheet
  bool video = false;     ///< an MP4 of the per-step images (needs ffmpeg on PATH)
};

/// Writes an episode's files as it runs. Call `OnStep` from the executor's on_step and `Finish` at
/// the end; episode.json is rewritten atomically after every step, so it is always readable.
class EpisodeWriter {
 public:
  explicit EpisodeWriter(EpisodeOutputOptions options);
  void OnStep(const control::EpisodeRecord& record, const control::StepArtifacts& artifacts);
  /// Writes the final record, the contact sheet and the video. Returns a note about the video
  /// ("" if not asked for, else where it went or why there is none).
  std::string Finish(const control::EpisodeRecord& record);

 private:
  EpisodeOutputOptions options_;
  int steps_written_ = 0;
  std::vector<RgbImage> sheet_tiles_;  ///< one tile per step: camera view | top view, half size
  std::vector<std::string> frames_;    ///< per-step image files for the video
};

/// Creates `path` and its parents (like mkdir -p); throws Error on failure.
void MakeDirectories(const std::string& path);

}  // namespace declutter::tools
