#include "common/png_io.h"

#include <png.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "common/error.h"

namespace declutter {

RgbImage::RgbImage(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b)
    : width(w), height(h), data(static_cast<std::size_t>(3) * w * h) {
  for (std::size_t i = 0; i < data.size(); i += 3) {
    data[i] = r;
    data[i + 1] = g;
    data[i + 2] = b;
  }
}

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

void WritePng(const std::string& path, int width, int height, int bit_depth, int color_type,
              const std::uint8_t* rows, std::size_t row_bytes) {
  FilePtr f(std::fopen(path.c_str(), "wb"));
  if (!f) throw OutputError(path + ": cannot open for writing (" + std::strerror(errno) + ")");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw Error(path + ": libpng initialisation failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw OutputError(path + ": PNG write failed");
  }
  png_init_io(png, f.get());
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);  // our buffers are little-endian host order
  for (int v = 0; v < height; ++v) png_write_row(png, const_cast<png_bytep>(rows + v * row_bytes));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  // stdio buffers: a full disk shows at the flush or the close, which must not pass unnoticed.
  const bool flushed = std::fflush(f.get()) == 0 && !std::ferror(f.get());
  const int flush_errno = errno;
  const bool closed = std::fclose(f.release()) == 0;
  if (!flushed || !closed) {
    const std::string why = std::strerror(flushed ? errno : flush_errno);
    struct stat st;
    if (stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) std::remove(path.c_str());  // no partial file
    throw OutputError(path + ": write error (" + why + ")");
  }
}

}  // namespace

void WritePngRgb(const std::string& path, const RgbImage& image) {
  DECLUTTER_THROW_UNLESS(image.data.size() == static_cast<std::size_t>(3) * image.width * image.height,
                         image.data.size(), image.width, image.height);
  WritePng(path, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, image.data.data(), 3 * image.width);
}

void WritePngGray16(const std::string& path, int width, int height, const std::vector<std::uint16_t>& data) {
  DECLUTTER_THROW_UNLESS(data.size() == static_cast<std::size_t>(width) * height, data.size(), width, height);
  WritePng(path, width, height, 16, PNG_COLOR_TYPE_GRAY, reinterpret_cast<const std::uint8_t*>(data.data()),
           2 * width);
}

namespace {

// The largest image side read (the camera intrinsics' limit).
constexpr png_uint_32 kMaxPngSide = 8192;

// Reads any PNG into rows of the requested layout (8-bit RGB or 16-bit gray).
std::vector<std::uint8_t> ReadPng(const std::string& path, bool gray16, int* width, int* height) {
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) throw BadInput(path + ": cannot open PNG for reading");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw Error(path + ": libpng initialisation failed");
  }
  // The pixels live in `out`, constructed before setjmp: a libpng error (a truncated or corrupt
  // file) longjmps back here, and the exception thrown from here destroys `out` (a vector
  // constructed after the setjmp would be skipped by the longjmp and leak: found by fuzz/frame).
  std::vector<std::uint8_t> out;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw BadInput(path + ": not a readable PNG");
  }
  png_set_user_limits(png, kMaxPngSide, kMaxPngSide);  // larger images are rejected before any allocation
  png_init_io(png, f.get());
  png_read_info(png, info);
  *width = static_cast<int>(png_get_image_width(png, info));
  *height = static_cast<int>(png_get_image_height(png, info));
  const int color = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (gray16) {
    if (color != PNG_COLOR_TYPE_GRAY || depth != 16) {
      png_destroy_read_struct(&png, &info, nullptr);
      throw BadInput(path + ": expected a 16-bit grayscale PNG");
    }
    png_set_swap(png);
  } else {
    if (depth == 16) png_set_strip_16(png);
    if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (color == PNG_COLOR_TYPE_GRAY || color == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    if (color & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
  }
  png_read_update_info(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  const std::size_t want = static_cast<std::size_t>(*width) * (gray16 ? 2 : 3);
  if (row_bytes != want) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw BadInput(path + ": unsupported PNG layout (" + std::to_string(row_bytes) + " bytes per row for " +
                   std::to_string(*width) + " pixels)");
  }
  out.resize(row_bytes * *height);
  for (int v = 0; v < *height; ++v) png_read_row(png, out.data() + v * row_bytes, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return out;
}

}  // namespace

RgbImage ReadPngRgb(const std::string& path) {
  RgbImage img;
  img.data = ReadPng(path, false, &img.width, &img.height);
  return img;
}

std::vector<std::uint16_t> ReadPngGray16(const std::string& path, int* width, int* height) {
  const auto bytes = ReadPng(path, true, width, height);
  std::vector<std::uint16_t> out(bytes.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::uint16_t>(bytes[2 * i] | (bytes[2 * i + 1] << 8));
  return out;
}

}  // namespace declutter
