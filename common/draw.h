#pragma once
/// @file
/// Small raster drawing on RgbImage (common/png_io.h): lines, arrows, polygons, circles and text in
/// a built-in 5x7 bitmap font. Pixel coordinates: u to the right, v down, (0, 0) the top-left pixel's
/// centre. Everything outside the image is clipped; nothing throws.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/png_io.h"

namespace declutter {

/// An RGB colour.
struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
};

namespace colors {
inline constexpr Color kBlack{0, 0, 0};
inline constexpr Color kWhite{255, 255, 255};
inline constexpr Color kRed{220, 30, 30};
inline constexpr Color kGreen{30, 160, 60};
inline constexpr Color kBlue{40, 80, 220};
inline constexpr Color kGray{150, 150, 150};
inline constexpr Color kLightGray{225, 225, 225};
inline constexpr Color kOrange{240, 140, 20};
}  // namespace colors

/// Sets one pixel (ignored outside the image).
void SetPixel(RgbImage* image, int u, int v, Color color);
/// A straight line from a to b, `width_px` wide (>= 1).
void DrawLine(RgbImage* image, Eigen::Vector2d a, Eigen::Vector2d b, Color color, int width_px = 1);
/// A line from `from` to `to` with an arrow head at `to` (head length `head_px`).
void DrawArrow(RgbImage* image, Eigen::Vector2d from, Eigen::Vector2d to, Color color, int width_px = 1, double head_px = 8);
/// The outline of a closed polygon.
void DrawPolygon(RgbImage* image, const std::vector<Eigen::Vector2d>& polygon, Color color, int width_px = 1);
/// A filled simple polygon (even-odd scanline fill of pixel centres).
void FillPolygon(RgbImage* image, const std::vector<Eigen::Vector2d>& polygon, Color color);
/// A circle outline (filled when `filled`).
void DrawCircle(RgbImage* image, Eigen::Vector2d center, double radius_px, Color color, bool filled = false);
/// Text in the 5x7 font, each glyph scaled by `scale` (cell 6 x 8 pixels at scale 1), top-left at
/// (u, v). Letters are drawn upper-case; characters without a glyph are drawn as '?'. Newlines start
/// a new line.
void DrawText(RgbImage* image, int u, int v, const std::string& text, Color color, int scale = 1);
/// Width and height in pixels of `text` as DrawText draws it.
Eigen::Vector2i TextSize(const std::string& text, int scale = 1);
/// True if the font has a glyph for `c` (after upper-casing).
bool HasGlyph(char c);

}  // namespace declutter
