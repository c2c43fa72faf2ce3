#include "common/draw.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

namespace declutter {
namespace {

// The 5x7 font: 7 rows of 5 columns per glyph, '#' = ink. Designed for this project.
const std::map<char, std::array<const char*, 7>>& Font() {
  static const std::map<char, std::array<const char*, 7>> kFont = {
      {'0', {" ### ", "#   #", "#  ##", "# # #", "##  #", "#   #", " ### "}},
      {'1', {"  #  ", " ##  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "}},
      {'2', {" ### ", "#   #", "    #", "   # ", "  #  ", " #   ", "#####"}},
      {'3', {"#####", "   # ", "  #  ", "   # ", "    #", "#   #", " ### "}},
      {'4', {"   # ", "  ## ", " # # ", "#  # ", "#####", "   # ", "   # "}},
      {'5', {"#####", "#    ", "#### ", "    #", "    #", "#   #", " ### "}},
      {'6', {"  ## ", " #   ", "#    ", "#### ", "#   #", "#   #", " ### "}},
      {'7', {"#####", "    #", "   # ", "  #  ", " #   ", " #   ", " #   "}},
      {'8', {" ### ", "#   #", "#   #", " ### ", "#   #", "#   #", " ### "}},
      {'9', {" ### ", "#   #", "#   #", " ####", "    #", "   # ", " ##  "}},
      {'A', {" ### ", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"}},
      {'B', {"#### ", "#   #", "#   #", "#### ", "#   #", "#   #", "#### "}},
      {'C', {" ### ", "#   #", "#    ", "#    ", "#    ", "#   #", " ### "}},
      {'D', {"###  ", "#  # ", "#   #", "#   #", "#   #", "#  # ", "###  "}},
      {'E', {"#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#####"}},
      {'F', {"#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#    "}},
      {'G', {" ### ", "#   #", "#    ", "# ###", "#   #", "#   #", " ####"}},
      {'H', {"#   #", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"}},
      {'I', {" ### ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "}},
      {'J', {"  ###", "   # ", "   # ", "   # ", "   # ", "#  # ", " ##  "}},
      {'K', {"#   #", "#  # ", "# #  ", "##   ", "# #  ", "#  # ", "#   #"}},
      {'L', {"#    ", "#    ", "#    ", "#    ", "#    ", "#    ", "#####"}},
      {'M', {"#   #", "## ##", "# # #", "# # #", "#   #", "#   #", "#   #"}},
      {'N', {"#   #", "#   #", "##  #", "# # #", "#  ##", "#   #", "#   #"}},
      {'O', {" ### ", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "}},
      {'P', {"#### ", "#   #", "#   #", "#### ", "#    ", "#    ", "#    "}},
      {'Q', {" ### ", "#   #", "#   #", "#   #", "# # #", "#  # ", " ## #"}},
      {'R', {"#### ", "#   #", "#   #", "#### ", "# #  ", "#  # ", "#   #"}},
      {'S', {" ####", "#    ", "#    ", " ### ", "    #", "    #", "#### "}},
      {'T', {"#####", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  "}},
      {'U', {"#   #", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "}},
      {'V', {"#   #", "#   #", "#   #", "#   #", "#   #", " # # ", "  #  "}},
      {'W', {"#   #", "#   #", "#   #", "# # #", "# # #", "# # #", " # # "}},
      {'X', {"#   #", "#   #", " # # ", "  #  ", " # # ", "#   #", "#   #"}},
      {'Y', {"#   #", "#   #", " # # ", "  #  ", "  #  ", "  #  ", "  #  "}},
      {'Z', {"#####", "    #", "   # ", "  #  ", " #   ", "#    ", "#####"}},
      {' ', {"     ", "     ", "     ", "     ", "     ", "     ", "     "}},
      {'.', {"     ", "     ", "     ", "     ", "     ", " ##  ", " ##  "}},
      {',', {"     ", "     ", "     ", "     ", " ##  ", "  #  ", " #   "}},
      {':', {"     ", " ##  ", " ##  ", "     ", " ##  ", " ##  ", "     "}},
      {'-', {"     ", "     ", "     ", "#####", "     ", "     ", "     "}},
      {'+', {"     ", "  #  ", "  #  ", "#####", "  #  ", "  #  ", "     "}},
      {'=', {"     ", "     ", "#####", "     ", "#####", "     ", "     "}},
      {'_', {"     ", "     ", "     ", "     ", "     ", "     ", "#####"}},
      {'/', {"    #", "    #", "   # ", "  #  ", " #   ", "#    ", "#    "}},
      {'(', {"   # ", "  #  ", " #   ", " #   ", " #   ", "  #  ", "   # "}},
      {')', {" #   ", "  #  ", "   # ", "   # ", "   # ", "  #  ", " #   "}},
      {'[', {" ### ", " #   ", " #   ", " #   ", " #   ", " #   ", " ### "}},
      {']', {" ### ", "   # ", "   # ", "   # ", "   # ", "   # ", " ### "}},
      {'<', {"   # ", "  #  ", " #   ", "#    ", " #   ", "  #  ", "   # "}},
      {'>', {" #   ", "  #  ", "   # ", "    #", "   # ", "  #  ", " #   "}},
      {'%', {"##   ", "##  #", "   # ", "  #  ", " #   ", "#  ##", "   ##"}},
      {'#', {" # # ", " # # ", "#####", " # # ", "#####", " # # ", " # # "}},
      {'!', {"  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "     ", "  #  "}},
      {'?', {" ### ", "#   #", "    #", "   # ", "  #  ", "     ", "  #  "}},
      {'\'', {"  #  ", "  #  ", " #   ", "     ", "     ", "     ", "     "}},
      {'*', {"     ", "# # #", " ### ", "#####", " ### ", "# # #", "     "}},
  };
  return kFont;
}

void Dot(RgbImage* im, double u, double v, Color c, int width) {
  const int r0 = (width - 1) / 2, r1 = width / 2;
  const int cu = static_cast<int>(std::lround(u)), cv = static_cast<int>(std::lround(v));
  for (int du = -r0; du <= r1; ++du)
    for (int dv = -r0; dv <= r1; ++dv) SetPixel(im, cu + du, cv + dv, c);
}

}  // namespace

bool HasGlyph(char c) { return Font().count(static_cast<char>(std::toupper(static_cast<unsigned char>(c)))) > 0; }

void SetPixel(RgbImage* im, int u, int v, Color c) {
  if (u < 0 || v < 0 || u >= im->width || v >= im->height) return;
  std::uint8_t* p = im->at(u, v);
  p[0] = c.r, p[1] = c.g, p[2] = c.b;
}

void DrawLine(RgbImage* im, Eigen::Vector2d a, Eigen::Vector2d b, Color c, int width) {
  width = std::max(1, width);
  if (!a.allFinite() || !b.allFinite()) return;
  // Clip the parameter range to the image (expanded by the width) so that huge lines stay bounded.
  const double lo_u = -width - 1.0, hi_u = im->width + width + 1.0, lo_v = -width - 1.0, hi_v = im->height + width + 1.0;
  double t0 = 0, t1 = 1;
  const Eigen::Vector2d d = b - a;
  auto clip = [&](double p, double q) {
    if (p == 0) return q >= 0;
    const double r = q / p;
    if (p < 0) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
    return true;
  };
  if (!clip(-d.x(), a.x() - lo_u) || !clip(d.x(), hi_u - a.x()) || !clip(-d.y(), a.y() - lo_v) || !clip(d.y(), hi_v - a.y()))
    return;
  const Eigen::Vector2d p = a + t0 * d, q = a + t1 * d;
  const int steps = std::max(1, static_cast<int>(std::ceil((q - p).cwiseAbs().maxCoeff())));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d x = p + (q - p) * (static_cast<double>(i) / steps);
    Dot(im, x.x(), x.y(), c, width);
  }
}

void DrawArrow(RgbImage* im, Eigen::Vector2d from, Eigen::Vector2d to, Color c, int width, double head_px) {
  DrawLine(im, from, to, c, width);
  const Eigen::Vector2d d = to - from;
  if (d.norm() < 1e-9) return;
  const Eigen::Vector2d u = d.normalized(), n(-u.y(), u.x());
  const Eigen::Vector2d base = to - head_px * u;
  FillPolygon(im, {to, base + 0.5 * head_px * n, base - 0.5 * head_px * n}, c);
}

void DrawPolygon(RgbImage* im, const std::vector<Eigen::Vector2d>& poly, Color c, int width) {
  for (std::size_t i = 0; i < poly.size(); ++i) DrawLine(im, poly[i], poly[(i + 1) % poly.size()], c, width);
}

void FillPolygon(RgbImage* im, const std::vector<Eigen::Vector2d>& poly, Color c) {
  if (poly.size() < 3) return;
  double vmin = poly[0].y(), vmax = poly[0].y();
  for (const auto& p : poly) {
    if (!p.allFinite()) return;
    vmin = std::min(vmin, p.y()), vmax = std::max(vmax, p.y());
  }
  const int v0 = std::max(0, static_cast<int>(std::ceil(vmin))), v1 = std::min(im->height - 1, static_cast<int>(std::floor(vmax)));
  std::vector<double> xs;
  for (int v = v0; v <= v1; ++v) {
    xs.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
      if ((a.y() <= v && b.y() > v) || (b.y() <= v && a.y() > v)) xs.push_back(a.x() + (v - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int u0 = std::max(0, static_cast<int>(std::ceil(xs[k]))), u1 = std::min(im->width - 1, static_cast<int>(std::floor(xs[k + 1])));
      for (int u = u0; u <= u1; ++u) SetPixel(im, u, v, c);
    }
  }
}

void DrawCircle(RgbImage* im, Eigen::Vector2d center, double r, Color c, bool filled) {
  if (!center.allFinite() || !(r >= 0)) return;
  const int u0 = std::max(0, static_cast<int>(std::floor(center.x() - r - 1)));
  const int u1 = std::min(im->width - 1, static_cast<int>(std::ceil(center.x() + r + 1)));
  const int v0 = std::max(0, static_cast<int>(std::floor(center.y() - r - 1)));
  const int v1 = std::min(im->height - 1, static_cast<int>(std::ceil(center.y() + r + 1)));
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const double d = std::hypot(u - center.x(), v - center.y());
      if (filled ? d <= r + 0.5 : std::abs(d - r) <= 0.5) SetPixel(im, u, v, c);
    }
}

void DrawText(RgbImage* im, int u, int v, const std::string& text, Color c, int scale) {
  scale = std::max(1, scale);
  int cu = u, cv = v;
  for (char ch : text) {
    if (ch == '\n') {
      cu = u, cv += 8 * scale;
      continue;
    }
    const char key = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    const auto it = Font().find(key);
    const auto& glyph = it != Font().end() ? it->second : Font().at('?');
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if (glyph[row][col] == '#')
          for (int a = 0; a < scale; ++a)
            for (int b = 0; b < scale; ++b) SetPixel(im, cu + col * scale + a, cv + row * scale + b, c);
    cu += 6 * scale;
  }
}

Eigen::Vector2i TextSize(const std::string& text, int scale) {
  scale = std::max(1, scale);
  int lines = 1, longest = 0, cur = 0;
  for (char ch : text) {
    if (ch == '\n') {
      ++lines, cur = 0;
      continue;
    }
    longest = std::max(longest, ++cur);
  }
  return {longest * 6 * scale, lines * 8 * scale};
}

}  // namespace declutter
