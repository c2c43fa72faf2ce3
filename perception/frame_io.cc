#include "perception/frame_io.h"

#include <cmath>

#include "common/error.h"

namespace declutter::perception {

std::vector<std::uint16_t> DepthToMillimetres(const DepthFrame& frame) {
  DECLUTTER_THROW_UNLESS(frame.depth_m.size() == frame.size(), "DepthFrame: depth size", frame.depth_m.size(), frame.size());
  std::vector<std::uint16_t> mm(frame.depth_m.size(), 0);
  for (std::size_t i = 0; i < mm.size(); ++i) {
    const double z_mm = std::round(1000.0 * frame.depth_m[i]);
    if (z_mm > 0 && z_mm <= 65535.0) mm[i] = static_cast<std::uint16_t>(z_mm);  // NaN fails both tests
  }
  return mm;
}

void WriteDepthPng(const std::string& path, const DepthFrame& frame) {
  WritePngGray16(path, frame.intrinsics.width, frame.intrinsics.height, DepthToMillimetres(frame));
}

void WriteRgbPng(const std::string& path, const DepthFrame& frame) {
  DECLUTTER_THROW_UNLESS(frame.rgb.size() == 3 * frame.size(), "DepthFrame has no RGB image", frame.rgb.size());
  RgbImage image;
  image.width = frame.intrinsics.width;
  image.height = frame.intrinsics.height;
  image.data = frame.rgb;
  WritePngRgb(path, image);
}

void LabelColour(std::int32_t label, std::uint8_t rgb[3]) {
  const auto set = [&](int r, int g, int b) {
    rgb[0] = static_cast<std::uint8_t>(r);
    rgb[1] = static_cast<std::uint8_t>(g);
    rgb[2] = static_cast<std::uint8_t>(b);
  };
  switch (label) {
    case kLabelNothing: return set(0, 0, 0);
    case kLabelTable: return set(110, 110, 110);
    case kLabelRobot: return set(30, 40, 120);
    case kLabelBin: return set(120, 80, 40);
    default: break;
  }
  if (label < 0) return set(255, 255, 255);  // unknown negative label
  // Hue by the golden angle, full saturation, bright: neighbouring ids get clearly different colours.
  const double h = std::fmod(label * 137.50776405, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = 1, g = x; break;
    case 1: r = x, g = 1; break;
    case 2: g = 1, b = x; break;
    case 3: g = x, b = 1; break;
    case 4: r = x, b = 1; break;
    default: r = 1, b = x; break;
  }
  set(static_cast<int>(55 + 200 * r), static_cast<int>(55 + 200 * g), static_cast<int>(55 + 200 * b));
}

RgbImage LabelImage(const DepthFrame& frame) {
  DECLUTTER_THROW_UNLESS(frame.labels.size() == frame.size(), "DepthFrame has no label image", frame.labels.size());
  RgbImage image(frame.intrinsics.width, frame.intrinsics.height);
  for (std::size_t i = 0; i < frame.labels.size(); ++i) LabelColour(frame.labels[i], &image.data[3 * i]);
  return image;
}

void WriteLabelPng(const std::string& path, const DepthFrame& frame) { WritePngRgb(path, LabelImage(frame)); }

nlohmann::json FrameJson(const DepthFrame& frame) {
  nlohmann::json rotation = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rotation.push_back({frame.X_BC(r, 0), frame.X_BC(r, 1), frame.X_BC(r, 2)});
  const Eigen::Vector3d t = frame.X_BC.translation();
  return {{"width", frame.intrinsics.width},
          {"height", frame.intrinsics.height},
          {"intrinsics", ConfigToJson(frame.intrinsics)},
          {"X_BC", {{"rotation", rotation}, {"translation", {t.x(), t.y(), t.z()}}}},
          {"timestamp_s", frame.timestamp_s},
          {"depth_png", "millimetres, 16-bit, 0 = invalid"},
          {"metadata", frame.metadata}};
}

DepthFrame ReadFrame(const std::string& frame_json_path, const std::string& depth_png_path) {
  const nlohmann::json j = LoadJsonFile(frame_json_path);
  const JsonReader r(j, frame_json_path);
  DepthFrame frame;
  ReadConfig(r.Child("intrinsics"), &frame.intrinsics);
  r.Optional("timestamp_s", &frame.timestamp_s);
  const JsonReader pose = r.Child("X_BC");
  Eigen::Vector3d t;
  pose.Required("translation", &t);
  const std::vector<JsonReader> rows = pose.Elements("rotation");
  if (rows.size() != 3) pose.Fail("rotation", "expected 3 rows");
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json& row = rows[i].json();
    if (!row.is_array() || row.size() != 3) rows[i].Fail("expected 3 numbers");
    for (int c = 0; c < 3; ++c) {
      if (!row[c].is_number()) rows[i].Fail("expected numbers");
      R(i, c) = row[c].get<double>();
    }
  }
  if (!(R.transpose() * R - Eigen::Matrix3d::Identity()).isZero(1e-6)) pose.Fail("rotation", "not a rotation matrix");
  frame.X_BC.linear() = R;
  frame.X_BC.translation() = t;
  if (r.Has("metadata")) frame.metadata = j.at("metadata");
  int width = 0, height = 0;
  const std::vector<std::uint16_t> mm = ReadPngGray16(depth_png_path, &width, &height);
  if (width != frame.intrinsics.width || height != frame.intrinsics.height)
    throw BadInput(depth_png_path + ": image is " + std::to_string(width) + "x" + std::to_string(height) + " but " +
                   frame_json_path + " says " + std::to_string(frame.intrinsics.width) + "x" +
                   std::to_string(frame.intrinsics.height));
  frame.depth_m.resize(mm.size());
  for (std::size_t i = 0; i < mm.size(); ++i) frame.depth_m[i] = mm[i] == 0 ? NAN : 0.001f * mm[i];
  return frame;
}

}  // namespace declutter::perception
