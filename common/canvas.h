#pragma once
/// @file
/// Vector drawing with cairo for the episode images: antialiased lines, polygons and text in the
/// DejaVu Sans font, drawn at the size they are shown, onto a raster image (PNG) or an SVG file. The
/// same drawing code makes both, so a top view is a PNG tile and an SVG for papers.
///
/// Coordinates are pixels (SVG: points), x to the right, y down, (0, 0) the top-left corner of the
/// top-left pixel. Nothing outside the canvas is drawn; drawing never throws.

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "common/draw.h"
#include "common/png_io.h"

namespace declutter {

/// The colour of object id `id` in every episode image (camera panel, top view, every step): a fixed
/// palette of 12 well-separated colours, repeating; none of them is the red, green, blue or magenta
/// used for blocked, free, push and chosen.
Color IdColor(int id);

/// Horizontal anchor of a text.
enum class TextAlign { kLeft, kCenter, kRight };

/// A cairo drawing surface: a raster image or an SVG file. Move-only.
class Canvas {
 public:
  /// A `width` x `height` raster canvas filled with `background`. Throws BadInput for a size outside
  /// 1..16384.
  static Canvas Raster(int width, int height, Color background = colors::kWhite);
  /// A `width` x `height` SVG canvas written to `path` by `Finish` (or the destructor), white
  /// background. Throws Error if the file cannot be created.
  static Canvas Svg(const std::string& path, double width, double height);
  ~Canvas();
  Canvas(Canvas&&) noexcept;
  Canvas& operator=(Canvas&&) noexcept;

  double width() const { return width_; }
  double height() const { return height_; }

  /// A straight line `width` wide; `dash` > 0 draws it dashed (dash length in px).
  void Line(Eigen::Vector2d a, Eigen::Vector2d b, Color color, double width = 1.0, double dash = 0.0);
  /// A line with a filled arrow head of length `head` at `to`.
  void Arrow(Eigen::Vector2d from, Eigen::Vector2d to, Color color, double width = 1.0, double head = 8.0);
  /// A closed polygon, filled (with `fill_alpha` opacity) when `fill` is set, outlined `width` wide
  /// when `stroke` is set.
  void Polygon(const std::vector<Eigen::Vector2d>& points, const Color* fill, const Color* stroke,
               double width = 1.0, double fill_alpha = 1.0);
  /// An axis-aligned rectangle (see Polygon).
  void Rect(double x, double y, double w, double h, const Color* fill, const Color* stroke, double width = 1.0,
            double fill_alpha = 1.0);
  /// A circle (see Polygon).
  void Circle(Eigen::Vector2d center, double radius, const Color* fill, const Color* stroke, double width = 1.0);
  /// `text` (UTF-8, one line) at `size` px in DejaVu Sans (bold when `bold`), the top of its line box at
  /// y, anchored at x by `align`. With `halo` it gets a white outline (legible over pictures).
  void Text(double x, double y, const std::string& text, double size, Color color,
            TextAlign align = TextAlign::kLeft, bool bold = false, bool halo = false);
  /// The advance width of `text` as `Text` draws it.
  double TextWidth(const std::string& text, double size, bool bold = false) const;
  /// `text` wrapped into lines of at most `max_width` px, drawn from y down; returns the y below the
  /// last line. Words longer than a line are not split.
  double WrappedText(double x, double y, double max_width, const std::string& text, double size, Color color,
                     bool bold = false);
  /// The line height of text at `size` px.
  static double LineHeight(double size) { return size * 1.25; }
  /// Draws the region (u0, v0, w, h) of `image` scaled into the rectangle (x, y, dw, dh), bilinear.
  void Image(const RgbImage& image, int u0, int v0, int w, int h, double x, double y, double dw, double dh);
  /// Restricts drawing to the rectangle until the matching PopClip.
  void PushClip(double x, double y, double w, double h);
  void PopClip();

  /// The pixels of a raster canvas (throws Error for an SVG canvas).
  RgbImage ToRgbImage() const;
  /// Writes a raster canvas as PNG (throws Error on failure or for an SVG canvas).
  void WritePng(const std::string& path) const;
  /// Finishes an SVG canvas (writes the file); further drawing is ignored. No effect on a raster.
  void Finish();

 private:
  struct Impl;
  Canvas() = default;
  std::unique_ptr<Impl> impl_;
  double width_ = 0, height_ = 0;
};

}  // namespace declutter
