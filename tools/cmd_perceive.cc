// `declutter perceive SCENE --out DIR`: render a scene's Kinect frame, segment it, compare with the truth.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "perception/cloud.h"
#include "perception/evaluation.h"
#include "perception/frame_io.h"
#include "perception/segmentation_report.h"
#include "perception/tabletop.h"
#include "sim/kinect.h"
#include "sim/scene_io.h"
#include "tools/cli.h"
#include "tools/perception_run.h"
#ifdef DECLUTTER_WITH_ROS
#include "control/ros/bag.h"
#endif

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter perceive SCENE --out DIR [--seed S] [--config FILE] [--no-noise]\n"
    "       declutter perceive --bag FILE.bag --out DIR [--frame K] [--config FILE] [--topic T]\n"
    "                          [--camera-info-topic T] [--base-frame F]\n"
    "\n"
    "Renders the synthetic Kinect frame of a scene (arm at home), segments it with the tabletop\n"
    "pipeline (RANSAC table plane, table outline, prism, VCCS supervoxels + LCCP, thesis §4.1) and\n"
    "compares the segments with the simulator's object-id image.\n"
    "\n"
    "arguments:\n"
    "  SCENE            a scene file (scenes/*.json)\n"
    "options:\n"
    "  --out DIR        output folder (created if missing; required)\n"
    "  --seed S         seed of the sensor noise (default 0)\n"
    "  --config FILE    segmentation config JSON (fields of perception::SegmentationConfig;\n"
    "                   default: the built-in defaults, the thesis' final parameters)\n"
    "  --no-noise       render clean depth\n"
    "\n"
    "writes into DIR:\n"
    "  report.json               status, table plane, per-stage CPU times [ms], objects (points, centroid,\n"
    "                            box, hull size), dropped segments, and the evaluation: objects found vs\n"
    "                            true, per-object IoU, over-/under-segmentation, unmatched segments\n"
    "  segmentation_camera.png   camera view, one colour per segment (white: dropped small segments)\n"
    "  segmentation_top.png      top view over the table outline, 2 mm per pixel, with object boxes\n"
    "  labels_truth.png          the ground-truth object-id image\n"
    "  object_K.pcd              the points of object K in the robot base frame (binary PCD)\n"
    "\n"
    "with --bag (a bag recorded by `declutter run --backend ros --bag FILE.bag`; needs ROS): segments\n"
    "each frame the executor perceived (on --topic, default /declutter/sensed/points, with the\n"
    "intrinsics on --camera-info-topic, default /declutter/sensed/camera_info), placed with the bag's\n"
    "/tf_static and /tf in --base-frame (default base_link), or only frame --frame K (0 = the first);\n"
    "writes DIR/frames.json and per frame DIR/frame_K/ with report.json, segmentation_camera.png,\n"
    "segmentation_top.png and object_K.pcd (no ground truth, so no evaluation).\n"
    "\n"
    "exit codes: 0 segmented (with --bag: every frame), 8 the pipeline reported a status other than ok\n"
    "            (no table in view, no valid depth; with --bag: for at least one frame; report.json and\n"
    "            the pictures are written all the same), 2 bad scene, bag, config or arguments,\n"
    "            6 --bag in a build without ROS, 1 internal error\n"
    "\n"
    "examples:\n"
    "  declutter perceive scenes/adjacent_pair.json --out /tmp/perceive\n"
    "  declutter perceive scenes/adjacent_pair.json --seed 3 --config my_seg.json --out /tmp/p3\n"
    "  declutter perceive --bag episode.bag --out /tmp/bag_frames\n";

/// `perceive --bag`: segment every frame of a recorded bag (or --frame K) offline.
int PerceiveBag(const Args& args) {
  const std::string bag = args.Str("bag", "");
  const std::string out = args.RequiredStr("out");
  if (args.Has("seed") || args.Has("no-noise"))
    throw BadInput("perceive: --seed and --no-noise shape a rendered frame; a bag's frames are recorded");
  const perception::SegmentationConfig config =
      args.Has("config") ? LoadConfigFile<perception::SegmentationConfig>(args.Str("config", "")) : perception::SegmentationConfig{};
#ifdef DECLUTTER_WITH_ROS
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw BadInput("perceive: --out " + out + ": cannot create the folder (" + ec.message() + ")");
  const std::string scratch = out + "/bag_messages";
  const std::vector<perception::DepthFrame> frames =
      control::ReadBagFrames(bag, scratch, args.Str("topic", control::kSensedPointsTopic),
                             args.Str("camera-info-topic", control::kSensedCameraInfoTopic), args.Str("base-frame", "base_link"));
  std::filesystem::remove_all(scratch, ec);
  const long only = args.Has("frame") ? args.IntInRange("frame", 0, 0, static_cast<long>(frames.size()) - 1) : -1;
  nlohmann::json index = nlohmann::json::array();
  std::size_t not_ok = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (only >= 0 && static_cast<long>(k) != only) continue;
    const perception::SegmentationResult r = perception::SegmentTabletop(frames[k], config);
    const std::string dir = out + "/frame_" + std::to_string(k);
    std::filesystem::create_directories(dir);
    WritePngRgb(dir + "/segmentation_camera.png", perception::DrawCameraView(frames[k], r));
    WritePngRgb(dir + "/segmentation_top.png", perception::DrawTopView(r));
    for (std::size_t i = 0; i < r.scene.objects.size(); ++i) {
      pcl::PointCloud<pcl::PointXYZ> cloud;
      for (const auto& p : r.scene.objects[i].points_B)
        cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
      perception::WritePcd(dir + "/object_" + std::to_string(i) + ".pcd", cloud);
    }
    const nlohmann::json report = {{"bag", bag},
                                   {"frame", k},
                                   {"timestamp_s", frames[k].timestamp_s},
                                   {"camera_frame", frames[k].metadata.value("camera_frame", "")},
                                   {"build", BuildRevision()},
                                   {"config", ConfigToJson(config)},
                                   {"segmentation", perception::ToJson(r)}};
    WriteTextFile(dir + "/report.json", report.dump(2) + "\n");
    std::printf("frame %zu (t = %.3f s): status %s, %zu objects", k, frames[k].timestamp_s, perception::ToString(r.status),
                r.scene.objects.size());
    for (const auto& o : r.scene.objects) std::printf(" [%zu points]", o.points_B.size());
    std::printf("\n");
    index.push_back({{"frame", k}, {"dir", dir}, {"status", perception::ToString(r.status)}, {"objects", r.scene.objects.size()}});
    if (r.status != perception::PerceptionStatus::kOk) ++not_ok;
  }
  WriteTextFile(out + "/frames.json", index.dump(2) + "\n");
  std::printf("%s: %zu frames; wrote %s/frames.json and %s/frame_K/ (report.json, segmentation images, PCD files)\n",
              bag.c_str(), frames.size(), out.c_str(), out.c_str());
  if (not_ok > 0) std::printf("%s: %zu of %zu segmented frames with a status other than ok\n", bag.c_str(), not_ok,
                                index.size());
  return static_cast<int>(not_ok == 0 ? ExitCode::kOk : ExitCode::kPerceptionFailed);
#else
  (void)config;
  std::fprintf(stderr, "perceive: --bag needs a build with ROS (tools/setup.sh installs it)\n");
  return static_cast<int>(ExitCode::kUnavailable);
#endif
}

int RunPerceive(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"out"}, {"seed"}, {"config"}, {"no-noise", false}, {"bag"}, {"frame"}, {"topic"},
                     {"camera-info-topic"}, {"base-frame"}}, "perceive");
  if (args.Has("bag")) {
    args.RequirePositional(0, "no scene file with --bag");
    return PerceiveBag(args);
  }
  for (const char* o : {"frame", "topic", "camera-info-topic", "base-frame"})
    if (args.Has(o)) throw BadInput(std::string("perceive: --") + o + " reads a bag: give --bag FILE with it");
  args.RequirePositional(1, "a scene file");
  const std::string scene_path = args.positional()[0];
  const std::string out = args.RequiredStr("out");
  const std::uint64_t seed = args.Seed("seed", 0);
  const perception::SegmentationConfig config =
      args.Has("config") ? LoadConfigFile<perception::SegmentationConfig>(args.Str("config", "")) : perception::SegmentationConfig{};
  sim::KinectConfig kinect;
  if (args.Has("no-noise")) kinect.noise.enabled = false;
  const sim::Scene scene = sim::LoadScene(scene_path);

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw BadInput("perceive: --out " + out + ": cannot create the folder (" + ec.message() + ")");

  const PerceptionRun run = RunPerception(scene, seed, kinect, config);
  const perception::SegmentationResult& r = run.result;

  WritePngRgb(out + "/segmentation_camera.png", perception::DrawCameraView(run.frame, r));
  WritePngRgb(out + "/segmentation_top.png", perception::DrawTopView(r));
  perception::WriteLabelPng(out + "/labels_truth.png", run.frame);
  for (std::size_t i = 0; i < r.scene.objects.size(); ++i) {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    for (const auto& p : r.scene.objects[i].points_B)
      cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
    perception::WritePcd(out + "/object_" + std::to_string(i) + ".pcd", cloud);
  }
  nlohmann::json report = {{"scene", scene_path},
                           {"scene_name", scene.name},
                           {"seed", seed},
                           {"noise", kinect.noise.enabled},
                           {"build", BuildRevision()},
                           {"config", ConfigToJson(config)},
                           {"render_ms", run.render_ms},
                           {"segmentation", perception::ToJson(r)},
                           {"evaluation", perception::ToJson(run.evaluation)}};
  WriteTextFile(out + "/report.json", report.dump(2) + "\n");

  const perception::SegmentationEvaluation& e = run.evaluation;
  std::printf("%s: status %s%s%s\n", scene_path.c_str(), perception::ToString(r.status), r.message.empty() ? "" : ": ",
              r.message.c_str());
  std::printf("objects: %d found, %d true, %d matched (IoU >= 0.7), mean IoU %.3f; over-segmented %d, "
              "under-segmented %d, unmatched segments %d, dropped small segments %zu\n",
              e.found_objects, e.true_objects, e.matched_objects, e.mean_iou, e.over_segmented_objects,
              e.under_segmented_segments, e.unmatched_segments, r.dropped.size());
  const perception::StageTimes& t = r.times;
  std::printf("CPU times [ms]: points %.1f, plane %.1f, hull %.1f, prism %.1f, supervoxels %.1f, lccp %.1f, "
              "objects %.1f, total %.1f (wall clock %.1f; render %.1f)\n",
              t.points_ms, t.plane_ms, t.hull_ms, t.prism_ms, t.supervoxels_ms, t.lccp_ms, t.objects_ms, t.total_ms,
              t.wall_ms, run.render_ms);
  std::printf("wrote %s/report.json, segmentation_camera.png, segmentation_top.png, labels_truth.png, %zu PCD files\n",
              out.c_str(), r.scene.objects.size());
  return static_cast<int>(r.status == perception::PerceptionStatus::kOk ? ExitCode::kOk : ExitCode::kPerceptionFailed);
}

const bool kRegistered =
    RegisterCommand({"perceive", "render a scene's Kinect frame, segment it, compare with ground truth", kHelp, &RunPerceive});

}  // namespace
}  // namespace declutter::tools
