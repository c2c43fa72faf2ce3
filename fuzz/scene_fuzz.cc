// libFuzzer harness: the scene loader (sim::SceneFromJson over ParseJson), fields and geometry.
// Seeds: scenes/ (tools/fuzz.sh scene).

#include <cstddef>
#include <cstdint>

#include "common/json_reader.h"
#include "common/world_spec.h"
#include "fuzz/fuzz_util.h"
#include "sim/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace declutter;
  static const WorldSpec base = DefaultWorldSpec();
  fuzz::ExpectAcceptOrBadInput("scene loader", [&] {
    const nlohmann::json j = ParseJson(fuzz::Text(data, size), "fuzz.json");
    const sim::Scene scene = sim::SceneFromJson(j, "fuzz.json", base);
    // What is accepted must survive the round trip the episode record does (text, then load again).
    const std::string text = sim::SceneToText(scene, base);
    sim::SceneFromJson(ParseJson(text, "fuzz round trip"), "fuzz round trip", base);
  });
  return 0;
}
