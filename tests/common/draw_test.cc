#include <catch2/catch.hpp>

#include "common/draw.h"

using namespace declutter;

namespace {
int CountColor(const RgbImage& im, Color c) {
  int n = 0;
  for (int v = 0; v < im.height; ++v)
    for (int u = 0; u < im.width; ++u) {
      const auto* p = im.at(u, v);
      n += p[0] == c.r && p[1] == c.g && p[2] == c.b;
    }
  return n;
}
bool Is(const RgbImage& im, int u, int v, Color c) {
  const auto* p = im.at(u, v);
  return p[0] == c.r && p[1] == c.g && p[2] == c.b;
}
}  // namespace

TEST_CASE("Drawing: lines, polygons, circles are where they should be and clipped", "[common][draw]") {
  RgbImage im(40, 30, 255, 255, 255);
  DrawLine(&im, {2, 5}, {20, 5}, colors::kRed);
  CHECK(CountColor(im, colors::kRed) == 19);
  CHECK(Is(im, 2, 5, colors::kRed));
  CHECK(Is(im, 20, 5, colors::kRed));
  CHECK_FALSE(Is(im, 21, 5, colors::kRed));
  // A filled 10 x 10 square: 11 columns (both borders) x 10 rows (half-open rule: the bottom row
  // v = 20 belongs to the square below).
  FillPolygon(&im, {{10, 10}, {20, 10}, {20, 20}, {10, 20}}, colors::kBlue);
  CHECK(CountColor(im, colors::kBlue) == 110);
  DrawCircle(&im, {30, 20}, 3, colors::kGreen, true);
  CHECK(Is(im, 30, 20, colors::kGreen));
  CHECK_FALSE(Is(im, 30, 25, colors::kGreen));
  // Far outside or non-finite: nothing drawn, nothing crashes.
  RgbImage blank(10, 10, 0, 0, 0);
  DrawLine(&blank, {-1e9, -1e9}, {-1e9 + 1, -5e8}, colors::kWhite, 3);
  DrawLine(&blank, {0, 0}, {std::nan(""), 1}, colors::kWhite);
  FillPolygon(&blank, {{-50, -50}, {-40, -50}, {-40, -40}}, colors::kWhite);
  CHECK(CountColor(blank, colors::kWhite) == 0);
  DrawLine(&blank, {-1e6, 5}, {1e6, 5}, colors::kWhite);  // a huge line is clipped to the image
  CHECK(CountColor(blank, colors::kWhite) == 10);
  DrawArrow(&im, {2, 25}, {15, 25}, colors::kOrange, 1, 4);
  CHECK(Is(im, 15, 25, colors::kOrange));
  CHECK(Is(im, 12, 24, colors::kOrange));  // the head is wider than the shaft
}

TEST_CASE("Drawing: text glyphs for digits, letters and symbols", "[common][draw]") {
  for (char c : std::string("0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcxyz .,:-+=_/()[]<>%#!?'*")) CHECK(HasGlyph(c));
  CHECK_FALSE(HasGlyph('~'));
  CHECK(TextSize("o12", 2) == Eigen::Vector2i(36, 16));
  CHECK(TextSize("ab\nc", 1) == Eigen::Vector2i(12, 16));
  RgbImage im(40, 12, 0, 0, 0);
  DrawText(&im, 1, 1, "1", colors::kWhite);
  // Glyph '1': the bottom row is " ### ", the column of the stem is 2.
  CHECK(Is(im, 1 + 2, 1 + 0, colors::kWhite));
  CHECK(Is(im, 1 + 1, 1 + 6, colors::kWhite));
  CHECK_FALSE(Is(im, 1 + 0, 1 + 6, colors::kWhite));
  CHECK(CountColor(im, colors::kWhite) == 10);
  // Different characters draw different pixels.
  RgbImage a(8, 10), b(8, 10);
  DrawText(&a, 0, 0, "8", colors::kWhite);
  DrawText(&b, 0, 0, "B", colors::kWhite);
  CHECK(a.data != b.data);
}
