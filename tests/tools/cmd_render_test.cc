// `declutter render` end to end: the files it writes and its exit codes (house rule 12).

#include <catch2/catch.hpp>

#include "tests/tools/declutter_cli.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/json_reader.h"
#include "common/paths.h"
#include "common/png_io.h"
#include "perception/frame_io.h"

using namespace declutter;

namespace {

using declutter::testing::Declutter;
using Run = declutter::testing::CliRun;

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("declutter_cmd_render_test_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

}  // namespace

TEST_CASE("declutter render writes depth, rgb, labels, cloud and frame.json", "[tools][render]") {
  const std::string dir = TempDir("ok");
  const std::string scene = DataPath("scenes/isolated_box.json");
  const Run run = Declutter("render " + scene + " --out " + dir + " --noise off --seed 3");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  for (const char* f : {"depth.png", "rgb.png", "labels.png", "cloud.pcd", "frame.json"})
    CHECK(std::filesystem::exists(dir + "/" + f));
  const perception::DepthFrame frame = perception::ReadFrame(dir + "/frame.json", dir + "/depth.png");
  CHECK(frame.intrinsics.width == 640);
  CHECK(frame.intrinsics.cx == 314.5);
  CHECK((frame.X_BC.translation() - Eigen::Vector3d(0.65, 0.0, 1.10)).norm() < 1e-9);  // models/world.json
  CHECK(!frame.metadata.at("gl_renderer").get<std::string>().empty());
  CHECK(frame.metadata.at("config").at("noise").at("enabled") == false);
  CHECK(frame.metadata.at("seed") == 3);
  // The isolated box (top at z = 0.08 m) is seen 1.02 m away below the camera axis's foot point.
  int box_top = 0;
  for (float z : frame.depth_m) box_top += std::abs(z - 1.02f) < 0.0015f;
  CHECK(box_top > 1000);
  const RgbImage labels = ReadPngRgb(dir + "/labels.png");
  CHECK(labels.width == 640);
}

TEST_CASE("declutter render: bad arguments exit with 2", "[tools][render]") {
  const std::string dir = TempDir("bad");
  const std::string scene = DataPath("scenes/isolated_box.json");
  CHECK(Declutter("render " + scene).exit_code == 2);                                   // no --out
  CHECK(Declutter("render " + scene + " --out " + dir + " --noise maybe").exit_code == 2);
  CHECK(Declutter("render /no/such/scene.json --out " + dir).exit_code == 2);
  CHECK(Declutter("render " + scene + " --out " + dir + " --config /no/such.json").exit_code == 2);
  CHECK(Declutter("render --help").exit_code == 0);
  CHECK(!std::filesystem::exists(dir + "/depth.png"));
}
