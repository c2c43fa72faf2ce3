#include "tools/episode_output.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "common/draw.h"
#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/json_reader.h"
#include "perception/segmentation_report.h"
#include "planning/gripper_model.h"
#include "planning/state_drawing.h"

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

// Nearest-neighbour resize to width `w`, keeping the aspect ratio.
RgbImage Resize(const RgbImage& in, int w) {
  const int h = std::max(1, in.height * w / std::max(1, in.width));
  RgbImage out(w, h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::uint8_t* p = in.at(u * in.width / w, v * in.height / h);
      std::uint8_t* q = out.at(u, v);
      q[0] = p[0];
      q[1] = p[1];
      q[2] = p[2];
    }
  return out;
}

// Pastes `tile` into `canvas` with its top-left corner at (u0, v0) (clipped).
void Paste(RgbImage* canvas, const RgbImage& tile, int u0, int v0) {
  for (int v = 0; v < tile.height; ++v)
    for (int u = 0; u < tile.width; ++u) {
      const int cu = u0 + u, cv = v0 + v;
      if (cu < 0 || cv < 0 || cu >= canvas->width || cv >= canvas->height) continue;
      const std::uint8_t* p = tile.at(u, v);
      std::uint8_t* q = canvas->at(cu, cv);
      q[0] = p[0];
      q[1] = p[1];
      q[2] = p[2];
    }
}

std::string StepName(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "step_%03d", index);
  return buf;
}

}  // namespace

EpisodeWriter::EpisodeWriter(EpisodeOutputOptions options) : options_(std::move(options)) {
  MakeDirectories(options_.dir);
}

void EpisodeWriter::OnStep(const control::EpisodeRecord& record, const control::StepArtifacts& artifacts) {
  WriteTextFile(options_.dir + "/episode.json", record.ToJson().dump(1) + "\n");
  if (!artifacts.state) return;  // the closing call: nothing new to draw
  const int index = steps_written_++;
  const std::string name = options_.dir + "/" + StepName(index);
  if (!artifacts.problem_pddl.empty()) WriteTextFile(name + ".pddl", artifacts.problem_pddl);
  if (!options_.images) return;
  static const planning::GripperModel gripper(DefaultGripperDimensions());
  RgbImage top = planning::DrawStateTopView(*artifacts.scene, *artifacts.state, gripper, 0.0015, artifacts.chosen_action);
  WritePngRgb(name + "_top.png", top);
  RgbImage camera;
  if (artifacts.frame && artifacts.segmentation) {
    camera = perception::DrawCameraView(*artifacts.frame, *artifacts.segmentation);
  } else if (artifacts.frame && !artifacts.frame->rgb.empty()) {
    camera = RgbImage(artifacts.frame->intrinsics.width, artifacts.frame->intrinsics.height);
    camera.data = artifacts.frame->rgb;
  }
  if (camera.width > 0) WritePngRgb(name + "_camera.png", camera);
  // The tile of this step: camera view and top view side by side, with the step and the action.
  const int tile_h = 240;
  RgbImage cam_small = camera.width > 0 ? Resize(camera, 320) : RgbImage(320, tile_h, 40, 40, 40);
  RgbImage top_small = Resize(top, top.width * tile_h / std::max(1, top.height));
  RgbImage tile(cam_small.width + top_small.width, tile_h + 20, 255, 255, 255);
  Paste(&tile, cam_small, 0, 20);
  Paste(&tile, top_small, cam_small.width, 20);
  const std::string rung =
      artifacts.relaxation_rung > 0 ? " (relaxed, rung " + std::to_string(artifacts.relaxation_rung) + ")" : "";
  DrawText(&tile, 4, 4, std::to_string(index) + ": " + artifacts.chosen_action + rung, colors::kBlack, 1);
  sheet_tiles_.push_back(tile);
  const std::string frame_file = name + "_tile.png";
  WritePngRgb(frame_file, tile);
  frames_.push_back(frame_file);
}

std::string EpisodeWriter::Finish(const control::EpisodeRecord& record) {
  WriteTextFile(options_.dir + "/episode.json", record.ToJson().dump(1) + "\n");
  if (options_.images && !sheet_tiles_.empty()) {
    const int cols = 2;
    const int tw = sheet_tiles_[0].width, th = sheet_tiles_[0].height;
    const int rows = (static_cast<int>(sheet_tiles_.size()) + cols - 1) / cols;
    RgbImage sheet(cols * tw, rows * th + 24, 255, 255, 255);
    for (std::size_t i = 0; i < sheet_tiles_.size(); ++i)
      Paste(&sheet, sheet_tiles_[i], static_cast<int>(i % cols) * tw, 24 + static_cast<int>(i / cols) * th);
    DrawText(&sheet, 4, 4, "outcome: " + record.outcome, colors::kBlack, 2);
    WritePngRgb(options_.dir + "/contact_sheet.png", sheet);
  }
  if (!options_.video) return "";
  if (frames_.empty()) return "no video: no step images (run with --images)";
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) return "no video: ffmpeg is not installed";
  const std::string cmd = "ffmpeg -y -loglevel error -framerate 1 -i '" + options_.dir +
                          "/step_%03d_tile.png' -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p '" +
                          options_.dir + "/episode.mp4'";
  if (std::system(cmd.c_str()) != 0) return "no video: ffmpeg failed";
  return options_.dir + "/episode.mp4";
}

}  // namespace declutter::tools
