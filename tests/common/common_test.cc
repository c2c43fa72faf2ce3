#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "common/gripper_dimensions.h"
#include "common/hash.h"
#include "common/json_reader.h"
#include "common/png_io.h"
#include "common/rng.h"
#include "common/stats.h"
#include "common/world_spec.h"

using namespace declutter;

TEST_CASE("JsonReader names the offending field", "[common]") {
  const auto j = ParseJson(R"({"a": 1.5, "objects": [{"size": [0.1, -0.2, 0.3]}], "extra": 1})", "t.json");
  JsonReader r(j, "t.json");
  double a = 0;
  r.Required("a", &a);
  CHECK(a == 1.5);
  auto objs = r.Elements("objects");
  REQUIRE(objs.size() == 1);
  Eigen::Vector3d size;
  objs[0].Required("size", &size);
  try {
    objs[0].RequirePositive("size[1]", size.y());
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()) == "t.json: $.objects[0].size[1]: must be > 0 (got -0.200000)");
  }
  try {
    r.RejectUnknownKeys();
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()) == "t.json: $.extra: unknown field");
  }
  std::string s;
  CHECK_THROWS_AS(r.Required("a", &s), BadInput);
  CHECK_THROWS_AS(r.Required("missing", &a), BadInput);
}

TEST_CASE("Malformed JSON reports line and column", "[common]") {
  try {
    ParseJson("{\n  \"a\": 1,\n  \"b\": ]\n}", "bad.json");
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()).rfind("bad.json:3:", 0) == 0);
  }
}

TEST_CASE("JSON numbers beyond a double are bad input, not an internal error", "[common]") {
  // fuzz/regressions/scene: nlohmann's out_of_range (406) escaped ParseJson as an internal error.
  CHECK_THROWS_WITH(ParseJson("{\"x\": 1.5e705}", "s.json"), Catch::Contains("s.json: malformed JSON") &&
                                                                  Catch::Contains("number overflow"));
  CHECK_THROWS_AS(ParseJson("[-1e400]", "s.json"), BadInput);
}

TEST_CASE("Model files load and validate", "[common]") {
  const GripperDimensions g = DefaultGripperDimensions();
  CHECK(g.opening_width_m == Approx(0.07));
  CHECK(g.closed_width_m == Approx(0.03));
  CHECK(g.palm_height_m() == Approx(0.055));
  const WorldSpec w = DefaultWorldSpec();
  CHECK(w.table.size_m.x() >= 0.8);
  CHECK(w.table.size_m.y() >= 1.0);
  CHECK(w.table.Contains(w.table.center_m.x(), w.table.center_m.y()));
  CHECK_FALSE(w.table.Contains(w.bin.center_m.x(), w.bin.center_m.y()));

  const std::string path = "gripper_bad_test.json";
  std::ofstream(path) << R"({"opening_width_m": 0.07, "closed_width_m": 0.03, "finger_thickness_m": 0.03,
    "finger_depth_m": 0.06, "finger_length_m": 0.045, "tcp_from_mount_m": 0.10, "palm_mass_kg": 0.4,
    "finger_mass_kg": -0.05, "finger_friction": 1.0, "finger_kp_n_per_m": 2000, "finger_force_limit_n": 20})";
  try {
    LoadGripperDimensions(path);
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()).find("$.finger_mass_kg") != std::string::npos);
  }
  std::remove(path.c_str());
}

TEST_CASE("Rng is deterministic per seed and roughly normal", "[common]") {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Uniform01();
    CHECK(x == b.Uniform01());
    differs |= x != c.Uniform01();
  }
  CHECK(differs);
  Rng n(7);
  std::vector<double> v;
  for (int i = 0; i < 20000; ++i) v.push_back(n.Normal(1.0, 2.0));
  const Summary s = Summarize(v);
  CHECK(s.mean == Approx(1.0).margin(0.05));
  CHECK(s.stddev == Approx(2.0).epsilon(0.03));
  for (int i = 0; i < 1000; ++i) {
    const auto k = n.UniformInt(3, 5);
    CHECK((k >= 3 && k <= 5));
  }
}

TEST_CASE("PNG round trip (8-bit RGB and 16-bit gray)", "[common]") {
  RgbImage img(4, 3, 10, 20, 30);
  img.at(3, 2)[0] = 255;
  WritePngRgb("png_test_rgb.png", img);
  const RgbImage back = ReadPngRgb("png_test_rgb.png");
  CHECK(back.width == 4);
  CHECK(back.height == 3);
  CHECK(back.data == img.data);
  std::vector<std::uint16_t> depth = {0, 1000, 65535, 1234, 5, 6};
  WritePngGray16("png_test_gray.png", 3, 2, depth);
  int w = 0, h = 0;
  CHECK(ReadPngGray16("png_test_gray.png", &w, &h) == depth);
  CHECK_THROWS_AS(ReadPngGray16("png_test_rgb.png", &w, &h), BadInput);
  std::remove("png_test_rgb.png");
  std::remove("png_test_gray.png");
}

TEST_CASE("PNG readers reject truncated, oversized and unwritable files cleanly", "[common]") {
  // Truncated mid-image (fuzz/regressions/frame: the pixels leaked when libpng gave up mid-row).
  RgbImage img(64, 48, 10, 200, 30);
  WritePngRgb("png_test_trunc.png", img);
  std::string bytes;
  {
    std::ifstream in("png_test_trunc.png", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  REQUIRE(bytes.size() > 80);
  {
    std::ofstream out("png_test_trunc.png", std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() - 40));
  }
  CHECK_THROWS_AS(ReadPngRgb("png_test_trunc.png"), BadInput);
  // A header claiming 100000 x 100000 pixels is refused before anything is allocated.
  std::string huge = bytes.substr(0, 33);
  for (int k : {16, 20}) {  // IHDR width and height, big-endian
    huge[k] = 0, huge[k + 1] = 0x01, huge[k + 2] = static_cast<char>(0x86), huge[k + 3] = static_cast<char>(0xa0);
  }
  {
    std::ofstream out("png_test_trunc.png", std::ios::binary | std::ios::trunc);
    out.write(huge.data(), static_cast<std::streamsize>(huge.size()));
  }
  CHECK_THROWS_AS(ReadPngRgb("png_test_trunc.png"), BadInput);
  std::remove("png_test_trunc.png");
  // Writing into a folder that does not exist: OutputError naming the file.
  CHECK_THROWS_AS(WritePngRgb("/nonexistent_dir/x.png", img), OutputError);
  CHECK_THROWS_AS(WriteTextFile("/nonexistent_dir/x.json", "{}"), OutputError);
}

TEST_CASE("Hash is stable", "[common]") {
  CHECK(HashHex("") == "cbf29ce484222325");
  CHECK(HashHex("a") == "af63dc4c8601ec8c");
}
