#pragma once
/// @file
/// H.264 MP4 encoding through ffmpeg (started with common/process.h, no shell): raw RGB frames are
/// piped into `ffmpeg -f rawvideo ... -c:v libx264 -pix_fmt yuv420p -movflags +faststart`, which
/// browsers play. ffmpeg encodes in its own process while the caller goes on.

#include <memory>
#include <string>

#include "common/config_fields.h"
#include "common/png_io.h"
#include "common/process.h"

namespace declutter {

/// The fields of VideoEncoderConfig (common/config_fields.h).
#define DECLUTTER_VIDEO_ENCODER_CONFIG_FIELDS(FIELD)                                                                   \
  FIELD(double, fps, 10.0, InRangeAboveLow(0, 240), "frames per second of the video")                                  \
  FIELD(std::string, preset, "ultrafast",                                                                              \
        OneOf("ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower", "veryslow"),         \
        "libx264 preset (speed against file size)")                                                                    \
  FIELD(int, crf, 23, InRange(0, 51), "libx264 constant rate factor (quality; 18 = near lossless)")                    \
  FIELD(std::string, ffmpeg, "ffmpeg", Any(), "the program (a name on PATH or a path)")

/// Settings of a VideoEncoder.
struct VideoEncoderConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_VIDEO_ENCODER_CONFIG_FIELDS)
};

/// Writes one MP4 through one ffmpeg process (libx264 on one thread: at these frame sizes more
/// threads cost more CPU than they save; the episode and the renderer need the other cores).
/// Frames must all have the size given at construction (even width and height).
class VideoEncoder {
 public:
  /// Starts ffmpeg writing `path`, its messages going to `log_path`. Throws Error when ffmpeg cannot
  /// be started (not installed: check with FindProgram first), BadInput for an odd or empty size.
  VideoEncoder(const std::string& path, int width, int height, const VideoEncoderConfig& config,
               const std::string& log_path);
  /// Kills ffmpeg if Finish was not called (the file is then incomplete).
  ~VideoEncoder();

  /// Sends one frame. Throws BadInput for a frame of another size, Error when ffmpeg has stopped.
  void Add(const RgbImage& frame);
  /// Ends the input and waits (at most `timeout_s`) for ffmpeg to finish the file; returns its status.
  ProcessStatus Finish(double timeout_s = 120.0);
  /// Frames sent so far.
  long frames() const { return frames_; }

 private:
  std::unique_ptr<Process> ffmpeg_;
  int width_, height_;
  long frames_ = 0;
};

}  // namespace declutter
