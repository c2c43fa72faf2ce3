#pragma once
/// @file
/// Reports of a segmentation: JSON summaries (for report.json and benchmarks) and colour-coded
/// images (camera view and top view), used by `declutter perceive` and `declutter bench perception`.

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>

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

}  // namespace declutter::perception
