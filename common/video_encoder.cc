#include "common/video_encoder.h"

#include <cstdio>

#include "common/error.h"

namespace declutter {

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, const VideoEncoderConfig& config,
                           const std::string& log_path)
    : width_(width), height_(height) {
  DECLUTTER_THROW_UNLESS(width > 0 && height > 0 && width % 2 == 0 && height % 2 == 0,
                         "VideoEncoder: width and height must be positive and even (yuv420p)", width, height);
  ValidateConfig(config, "VideoEncoderConfig");
  char fps[32];
  std::snprintf(fps, sizeof fps, "%g", config.fps);
  const std::vector<std::string> argv = {config.ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
                                         "-f", "rawvideo", "-pix_fmt", "rgb24",
                                         "-s", std::to_string(width) + "x" + std::to_string(height),
                                         "-framerate", fps, "-i", "pipe:0",
                                         "-c:v", "libx264", "-threads", "1", "-preset", config.preset, "-crf", std::to_string(config.crf),
                                         "-pix_fmt", "yuv420p", "-r", fps, "-movflags", "+faststart", path};
  ProcessOptions options;
  options.stdin_pipe = true;
  options.stdout_path = log_path;
  options.stderr_path = log_path;
  ffmpeg_ = std::make_unique<Process>(argv, options);
}

VideoEncoder::~VideoEncoder() = default;  // Process kills a child that was not waited for

void VideoEncoder::Add(const RgbImage& frame) {
  DECLUTTER_THROW_UNLESS(frame.width == width_ && frame.height == height_, "VideoEncoder: frame size", frame.width,
                         frame.height, width_, height_);
  ffmpeg_->WriteStdin(frame.data.data(), frame.data.size());
  ++frames_;
}

ProcessStatus VideoEncoder::Finish(double timeout_s) { return ffmpeg_->Wait(timeout_s); }

}  // namespace declutter
