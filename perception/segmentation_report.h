#pragma once
/// @file
/// Reports of a segmentation: JSON summaries (for report.json and benchmarks) and colour-coded
/// images (camera view and top view), used by `declutter perceive` and `declutter bench perception`.

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>

#include "common/canvas.h"
#include "common/png_io.h"
#include "perception/depth_frame.h"
#include "perception/tabletop.h"

namespace declutter::perception {

/// The stage times as JSON: {"points_ms": ..., ..., "total_ms": ...}.
nlohmann::json ToJson(const StageTimes& times);
/// The result as JSON: status, message, table plane and outline, counts, stage times, dropped segments
/// and per object its id, number of points, centroid, box and hull size (not the points themselves).
nlohmann::json ToJson(const SegmentationResult& result);

/// Colour of segment `index` (a fixed, well-separated palette, repeating after 12).
std::array<std::uint8_t, 3> SegmentColor(int index);

/// The camera view: valid pixels shaded by depth, object pixels in their segment colour, dropped
/// segments in white. Precondition: `result` came from SegmentTabletop on `frame`.
RgbImage DrawCameraView(const DepthFrame& frame, const SegmentationResult& result);

/// The top view, looking down the table normal at `pixel_m` per pixel over the table outline: the
/// table outline in grey, object points in their segment colour, each object's box outline in white.
RgbImage DrawTopView(const SegmentationResult& result, double pixel_m = 0.002);

/// Where the camera panel put the image: canvas position of image pixel (u, v).
struct CameraPanelMap {
  double u0 = 0, v0 = 0;     ///< the crop's top-left image pixel corner
  double x = 0, y = 0;       ///< ... drawn here on the canvas
  double scale = 1;          ///< canvas px per image px
  Eigen::Vector2d ToCanvas(const Eigen::Vector2d& uv) const {
    return {x + (uv.x() + 0.5 - u0) * scale, y + (uv.y() + 0.5 - v0) * scale};
  }
};

/// The camera panel of a step: the part of the Kinect RGB image that shows the table, scaled into
/// the rectangle (x, y, w, h) of `canvas`, object segments blended over it in their id colour
/// (IdColor of the tracked id) with their ids. `scene.objects` is parallel to the segmentation's
/// objects; without a segmentation (ground-truth perception) the ids are placed at the projected
/// centroids. Draws a grey box with a note when the frame has no RGB image. Returns where it drew
/// the image.
CameraPanelMap DrawCameraPanel(const DepthFrame& frame, const SegmentationResult* segmentation,
                              const TabletopScene& scene, Canvas* canvas, double x, double y,
                               double w, double h);

}  // namespace declutter::perception
