// libFuzzer harness: the frame readers. An input is a depth PNG (read as 16-bit grey and as RGB), or
// a frame.json and a depth PNG separated by a line ";;; depth.png" (perception::ReadFrame, what
// `declutter render` writes). Seeds: fuzz/seeds/frame/ (tools/fuzz.sh frame).

#include <cstddef>
#include <cstdint>
#include <string>

#include "common/png_io.h"
#include "fuzz/fuzz_util.h"
#include "perception/frame_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace declutter;
  const std::string text = fuzz::Text(data, size);
  const std::string marker = "\n;;; depth.png\n";
  const auto split = text.find(marker);
  const std::string png = fuzz::ScratchPath("depth.png");
  if (split == std::string::npos) {
    fuzz::WriteBytes(png, data, size);
    fuzz::ExpectAcceptOrBadInput("gray16 png", [&] {
      int w = 0, h = 0;
      ReadPngGray16(png, &w, &h);
    });
    fuzz::ExpectAcceptOrBadInput("rgb png", [&] { ReadPngRgb(png); });
    return 0;
  }
  const std::string json = fuzz::ScratchPath("frame.json");
  fuzz::WriteBytes(json, data, split);
  const std::size_t png_at = split + marker.size();
  fuzz::WriteBytes(png, data + png_at, size - png_at);
  fuzz::ExpectAcceptOrBadInput("frame", [&] { perception::ReadFrame(json, png); });
  return 0;
}
