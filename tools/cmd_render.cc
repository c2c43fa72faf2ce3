// `declutter render`: one synthetic Kinect frame of a scene, written as images, a cloud and frame.json.

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "common/json_reader.h"
#include "perception/cloud.h"
#include "perception/frame_io.h"
#include "sim/kinect.h"
#include "sim/scene_io.h"
#include "sim/world.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter render SCENE --out DIR [--noise on|off] [--seed S] [--near-mode] [--config FILE]\n"
    "\n"
    "Builds the MuJoCo world of SCENE (a scene file, see README \"Scene files\"), renders one frame of the\n"
    "synthetic Kinect v1 (640 x 480, fx = fy = 575.8157, cx = 314.5, cy = 235.5) headless through OSMesa,\n"
    "applies the Kinect noise model and writes into DIR (created if missing):\n"
    "  depth.png    depth in millimetres, 16-bit PNG (TUM convention, 0 = invalid)\n"
    "  rgb.png      the colour image\n"
    "  labels.png   the ground-truth object-id image in false colour\n"
    "  cloud.pcd    organised point cloud (x y z rgb) in the robot base frame B, NaN at invalid pixels\n"
    "  frame.json   intrinsics, camera pose X_BC, timestamp, renderer (GL_RENDERER, GL_VERSION), the\n"
    "               full sensor config including the noise settings, seed\n"
    "\n"
    "options:\n"
    "  --out DIR       output folder (required)\n"
    "  --noise on|off  the Kinect noise model; off gives the clean rendered depth (default: on)\n"
    "  --seed S        seed of the noise generator (default: 0)\n"
    "  --near-mode     Kinect for Windows near mode: valid range 0.4-3.0 m instead of 0.8-4.0 m\n"
    "  --config FILE   sensor config JSON: {\"intrinsics\": {...}, \"renderer\": {...}, \"noise\": {...},\n"
    "                  \"rgb\": true, \"labels\": true} (`declutter config kinect` lists the fields); --noise and\n"
    "                  --near-mode override it\n"
    "\n"
    "exit codes: 0 written, 2 bad arguments, scene or config, 1 internal error (e.g. OSMesa failed)\n"
    "\n"
    "examples:\n"
    "  declutter render scenes/isolated_box.json --out /tmp/frame\n"
    "  declutter render scenes/stack.json --out /tmp/clean --noise off\n";

int RunRender(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"out"}, {"noise"}, {"seed"}, {"near-mode", false}, {"config"}}, "render");
  args.RequirePositional(1, "one scene file");
  const std::string out_dir = args.RequiredStr("out");
  sim::KinectConfig config;
  if (args.Has("config")) {
    const std::string path = args.Str("config", "");
    config = LoadConfigFile<sim::KinectConfig>(path);
  }
  if (args.Has("noise")) config.noise.enabled = args.Choice("noise", "on", {"on", "off"}) == "on";
  if (args.Has("near-mode")) config.noise.near_mode = true;
  const std::uint64_t seed = args.Seed("seed", 0);
  ValidateConfig(config, "render");

  const sim::Scene scene = sim::LoadScene(args.positional()[0]);
  sim::SimWorld world(scene);
  world.Forward();
  sim::SyntheticKinect kinect(world.model(), config, seed);
  perception::DepthFrame frame = kinect.Capture(world.data());
  frame.metadata["scene"] = args.positional()[0];

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw BadInput("render: --out " + out_dir + ": cannot create the folder: " + ec.message());
  const auto path = [&](const char* name) { return (std::filesystem::path(out_dir) / name).string(); };
  perception::WriteDepthPng(path("depth.png"), frame);
  if (!frame.rgb.empty()) perception::WriteRgbPng(path("rgb.png"), frame);
  if (!frame.labels.empty()) perception::WriteLabelPng(path("labels.png"), frame);
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  perception::ToPointCloud(frame, {}, &cloud);
  perception::WritePcd(path("cloud.pcd"), cloud);
  WriteTextFile(path("frame.json"), perception::FrameJson(frame).dump(2) + "\n");

  std::size_t valid = 0;
  for (float z : frame.depth_m) valid += std::isfinite(z);
  std::printf("rendered %s: %d x %d, %zu valid depth pixels (%.1f%%), noise %s, seed %llu\nrenderer: %s (%s)\nwrote %s/{depth.png,rgb.png,labels.png,cloud.pcd,frame.json}\n",
              args.positional()[0].c_str(), frame.intrinsics.width, frame.intrinsics.height, valid,
              100.0 * valid / frame.size(), config.noise.enabled ? "on" : "off", static_cast<unsigned long long>(seed),
              kinect.renderer().gl_renderer().c_str(), kinect.renderer().gl_version().c_str(), out_dir.c_str());
  return static_cast<int>(ExitCode::kOk);
}

const bool kRegistered =
    RegisterCommand({"render", "render a scene's synthetic Kinect frame (depth, RGB, labels, cloud)", kHelp, &RunRender});

}  // namespace
}  // namespace declutter::tools
