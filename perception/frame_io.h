#pragma once
/// @file
/// Writing and reading `DepthFrame`s as files: depth as a 16-bit PNG in millimetres (TUM convention,
/// 0 = invalid), RGB as PNG, the label image in false colour, and frame.json (intrinsics, X_BC,
/// timestamp, metadata). Point clouds are in perception/cloud.h.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "common/json_reader.h"
#include "common/png_io.h"
#include "perception/depth_frame.h"

namespace declutter::perception {

/// Depth [m] -> millimetres, rounded; 0 where the depth is NaN, non-positive or beyond 65.535 m.
std::vector<std::uint16_t> DepthToMillimetres(const DepthFrame& frame);
/// Writes the depth as a 16-bit grayscale PNG in millimetres (0 = invalid).
void WriteDepthPng(const std::string& path, const DepthFrame& frame);
/// Writes the RGB image as PNG; throws BadInput if the frame has none.
void WriteRgbPng(const std::string& path, const DepthFrame& frame);
/// Distinct colour of a label: each object id its own hue (golden-angle spacing), the table grey, the
/// robot dark blue, the bin brown, nothing black.
void LabelColour(std::int32_t label, std::uint8_t rgb[3]);
/// The label image in false colour (LabelColour); throws BadInput if the frame has no labels.
RgbImage LabelImage(const DepthFrame& frame);
/// Writes LabelImage as PNG.
void WriteLabelPng(const std::string& path, const DepthFrame& frame);

/// frame.json: {"intrinsics", "X_BC": {"rotation": 3x3 rows, "translation"}, "timestamp_s",
/// "metadata", "width", "height"}.
nlohmann::json FrameJson(const DepthFrame& frame);
/// Reads a frame back from frame.json and a millimetre depth PNG (RGB and labels are not read).
/// Throws BadInput naming the file and field on malformed input or mismatched sizes.
DepthFrame ReadFrame(const std::string& frame_json_path, const std::string& depth_png_path);

}  // namespace declutter::perception
