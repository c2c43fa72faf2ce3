#include "common/canvas.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"

namespace declutter {

Color IdColor(int id) {
  // Well separated, mid-saturated; chosen apart from the semantic red/green/blue/magenta overlays.
  static const Color kPalette[12] = {{31, 119, 180},  {255, 127, 14},  {148, 103, 189}, {23, 190, 207},
                                     {188, 189, 34},  {140, 86, 75},   {247, 182, 210}, {127, 127, 127},
                                     {174, 199, 232}, {255, 187, 120}, {152, 223, 138}, {219, 219, 141}};
  const int n = 12;
  return kPalette[((id % n) + n) % n];
}

struct Canvas::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  bool svg = false;
  bool finished = false;
  ~Impl() {
    if (cr) cairo_destroy(cr);
    if (surface) {
      cairo_surface_finish(surface);
      cairo_surface_destroy(surface);
    }
  }
};

namespace {

void SetSource(cairo_t* cr, Color c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

void SetFont(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

void SetupContext(cairo_t* cr) {
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_SLIGHT);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_ON);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
}

}  // namespace

Canvas Canvas::Raster(int width, int height, Color background) {
  DECLUTTER_THROW_UNLESS(width >= 1 && height >= 1 && width <= 16384 && height <= 16384, width, height);
  Canvas c;
  c.impl_ = std::make_unique<Impl>();
  c.impl_->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  if (cairo_surface_status(c.impl_->surface) != CAIRO_STATUS_SUCCESS)
    throw Error("cairo: cannot create a " + std::to_string(width) + "x" + std::to_string(height) + " image");
  c.impl_->cr = cairo_create(c.impl_->surface);
  SetupContext(c.impl_->cr);
  c.width_ = width;
  c.height_ = height;
  SetSource(c.impl_->cr, background);
  cairo_paint(c.impl_->cr);
  return c;
}

Canvas Canvas::Svg(const std::string& path, double width, double height) {
  DECLUTTER_THROW_UNLESS(width > 0 && height > 0, width, height);
  Canvas c;
  c.impl_ = std::make_unique<Impl>();
  c.impl_->svg = true;
  c.impl_->surface = cairo_svg_surface_create(path.c_str(), width, height);
  if (cairo_surface_status(c.impl_->surface) != CAIRO_STATUS_SUCCESS) throw Error(path + ": cannot create the SVG file");
  c.impl_->cr = cairo_create(c.impl_->surface);
  SetupContext(c.impl_->cr);
  c.width_ = width;
  c.height_ = height;
  SetSource(c.impl_->cr, colors::kWhite);
  cairo_paint(c.impl_->cr);
  return c;
}

Canvas::~Canvas() = default;
Canvas::Canvas(Canvas&&) noexcept = default;
Canvas& Canvas::operator=(Canvas&&) noexcept = default;

void Canvas::Line(Eigen::Vector2d a, Eigen::Vector2d b, Color color, double width, double dash) {
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  SetSource(cr, color);
  cairo_set_line_width(cr, width);
  if (dash > 0) {
    const double d[2] = {dash, dash};
    cairo_set_dash(cr, d, 2, 0);
  }
  cairo_move_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
  cairo_stroke(cr);
  cairo_restore(cr);
}

void Canvas::Arrow(Eigen::Vector2d from, Eigen::Vector2d to, Color color, double width, double head) {
  const Eigen::Vector2d d = to - from;
  const double len = d.norm();
  if (!(len > 1e-9)) return;
  const Eigen::Vector2d u = d / len, n(-u.y(), u.x());
  const double h = std::min(head, 0.6 * len + width);
  const Eigen::Vector2d base = to - h * u;
  Line(from, base, color, width);
  const std::vector<Eigen::Vector2d> tip = {to, base + 0.45 * h * n, base - 0.45 * h * n};
  Polygon(tip, &color, nullptr);
}

namespace {
// Fills and/or strokes the current path, then clears it.
void FillAndStroke(cairo_t* cr, const Color* fill, double fill_alpha, const Color* stroke, double width) {
  if (fill) {
    SetSource(cr, *fill, fill_alpha);
    if (stroke) cairo_fill_preserve(cr); else cairo_fill(cr);
  }
  if (stroke) {
    SetSource(cr, *stroke);
    cairo_set_line_width(cr, width);
    cairo_stroke(cr);
  }
  cairo_new_path(cr);
}
}  // namespace

void Canvas::Polygon(const std::vector<Eigen::Vector2d>& points, const Color* fill, const Color* stroke, double width,
                     double fill_alpha) {
  if (points.size() < 2) return;
  cairo_t* cr = impl_->cr;
  cairo_new_path(cr);
  cairo_move_to(cr, points[0].x(), points[0].y());
  for (std::size_t i = 1; i < points.size(); ++i) cairo_line_to(cr, points[i].x(), points[i].y());
  cairo_close_path(cr);
  FillAndStroke(cr, fill, fill_alpha, stroke, width);
}

void Canvas::Rect(double x, double y, double w, double h, const Color* fill, const Color* stroke, double width,
                  double fill_alpha) {
  Polygon({{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, fill, stroke, width, fill_alpha);
}

void Canvas::Circle(Eigen::Vector2d center, double radius, const Color* fill, const Color* stroke, double width) {
  cairo_t* cr = impl_->cr;
  cairo_new_path(cr);
  cairo_arc(cr, center.x(), center.y(), radius, 0, 2 * M_PI);
  FillAndStroke(cr, fill, 1.0, stroke, width);
}

double Canvas::TextWidth(const std::string& text, double size, bool bold) const {
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  SetFont(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_restore(cr);
  return e.x_advance;
}

void Canvas::Text(double x, double y, const std::string& text, double size, Color color, TextAlign align, bool bold,
                  bool halo) {
  if (text.empty()) return;
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  SetFont(cr, size, bold);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  cairo_text_extents_t te;
  cairo_text_extents(cr, text.c_str(), &te);
  double x0 = x;
  if (align == TextAlign::kCenter) x0 = x - te.x_advance / 2;
  if (align == TextAlign::kRight) x0 = x - te.x_advance;
  // The line box is LineHeight(size) tall with the glyphs' ascent+descent centred in it.
  const double baseline = y + (LineHeight(size) - (fe.ascent + fe.descent)) / 2 + fe.ascent;
  cairo_move_to(cr, x0, baseline);
  if (halo) {
    cairo_text_path(cr, text.c_str());
    SetSource(cr, colors::kWhite, 0.9);
    cairo_set_line_width(cr, std::max(2.0, size / 5));
    cairo_stroke_preserve(cr);
    SetSource(cr, color);
    cairo_fill(cr);
  } else {
    SetSource(cr, color);
    cairo_show_text(cr, text.c_str());
  }
  cairo_new_path(cr);
  cairo_restore(cr);
}

double Canvas::WrappedText(double x, double y, double max_width, const std::string& text, double size, Color color,
                           bool bold) {
  std::istringstream words(text);
  std::string word, line;
  auto flush = [&] {
    if (line.empty()) return;
    Text(x, y, line, size, color, TextAlign::kLeft, bold);
    y += LineHeight(size);
    line.clear();
  };
  while (words >> word) {
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (!line.empty() && TextWidth(candidate, size, bold) > max_width) {
      flush();
      line = word;
    } else {
      line = candidate;
    }
  }
  flush();
  return y;
}

void Canvas::Image(const RgbImage& image, int u0, int v0, int w, int h, double x, double y, double dw, double dh) {
  u0 = std::clamp(u0, 0, std::max(0, image.width - 1));
  v0 = std::clamp(v0, 0, std::max(0, image.height - 1));
  w = std::clamp(w, 0, image.width - u0);
  h = std::clamp(h, 0, image.height - v0);
  if (w <= 0 || h <= 0 || !(dw > 0) || !(dh > 0)) return;
  cairo_surface_t* src = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_surface_flush(src);
  unsigned char* dst = cairo_image_surface_get_data(src);
  const int stride = cairo_image_surface_get_stride(src);
  for (int v = 0; v < h; ++v) {
    auto* row = reinterpret_cast<std::uint32_t*>(dst + v * stride);
    for (int u = 0; u < w; ++u) {
      const std::uint8_t* p = image.at(u0 + u, v0 + v);
      row[u] = (0xFFu << 24) | (static_cast<std::uint32_t>(p[0]) << 16) | (static_cast<std::uint32_t>(p[1]) << 8) | p[2];
    }
  }
  cairo_surface_mark_dirty(src);
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  cairo_rectangle(cr, x, y, dw, dh);
  cairo_clip(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, dw / w, dh / h);
  cairo_set_source_surface(cr, src, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
  cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(src);
}

void Canvas::PushClip(double x, double y, double w, double h) {
  cairo_save(impl_->cr);
  cairo_rectangle(impl_->cr, x, y, w, h);
  cairo_clip(impl_->cr);
}

void Canvas::PopClip() { cairo_restore(impl_->cr); }

RgbImage Canvas::ToRgbImage() const {
  if (impl_->svg) throw Error("Canvas::ToRgbImage: an SVG canvas has no pixels");
  cairo_surface_flush(impl_->surface);
  const int w = cairo_image_surface_get_width(impl_->surface), h = cairo_image_surface_get_height(impl_->surface);
  const int stride = cairo_image_surface_get_stride(impl_->surface);
  const unsigned char* data = cairo_image_surface_get_data(impl_->surface);
  RgbImage out(w, h);
  for (int v = 0; v < h; ++v) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + v * stride);
    for (int u = 0; u < w; ++u) {
      std::uint8_t* q = out.at(u, v);
      q[0] = (row[u] >> 16) & 0xFF;
      q[1] = (row[u] >> 8) & 0xFF;
      q[2] = row[u] & 0xFF;
    }
  }
  return out;
}

void Canvas::WritePng(const std::string& path) const { WritePngRgb(path, ToRgbImage()); }

void Canvas::Finish() {
  if (!impl_ || !impl_->svg || impl_->finished) return;
  cairo_surface_finish(impl_->surface);
  impl_->finished = true;
}

}  // namespace declutter
