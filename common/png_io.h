#pragma once
/// @file
/// PNG writing and reading (libpng) for depth, RGB, label and drawing images.

#include <cstdint>
#include <string>
#include <vector>

namespace declutter {

/// An 8-bit RGB image, row-major, top row first: pixel (u, v) is at `data[3 * (v * width + u)]`.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;  ///< 3 * width * height bytes
  RgbImage() = default;
  RgbImage(int w, int h, std::uint8_t r = 0, std::uint8_t g = 0, std::uint8_t b = 0);
  std::uint8_t* at(int u, int v) { return &data[3 * (static_cast<std::size_t>(v) * width + u)]; }
  const std::uint8_t* at(int u, int v) const { return &data[3 * (static_cast<std::size_t>(v) * width + u)]; }
};

/// Writes an 8-bit RGB PNG. Throws Error if the file cannot be written.
void WritePngRgb(const std::string& path, const RgbImage& image);
/// Writes a 16-bit grayscale PNG (e.g. depth in millimetres, TUM convention: 0 = invalid).
void WritePngGray16(const std::string& path, int width, int height, const std::vector<std::uint16_t>& data);
/// Reads an 8-bit RGB (or RGBA, alpha dropped) PNG. Throws BadInput naming the file on failure.
RgbImage ReadPngRgb(const std::string& path);
/// Reads a 16-bit grayscale PNG. Throws BadInput naming the file on failure.
std::vector<std::uint16_t> ReadPngGray16(const std::string& path, int* width, int* height);

}  // namespace declutter
