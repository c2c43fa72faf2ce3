// `declutter predicates SCENE [--ground-truth] --out DIR`: the symbolic state of a scene, printed
// with the reason behind every fact, plus a top-view picture of the geometry behind it.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "common/canvas.h"
#include "common/draw.h"
#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/json_reader.h"
#include "common/png_io.h"
#include "perception/polygon_2d.h"
#include "planning/state_drawing.h"
#include "planning/symbolic_state.h"
#include "sim/ground_truth.h"
#include "sim/scene_io.h"
#include "tools/cli.h"
#include "tools/perception_run.h"
#ifdef DECLUTTER_WITH_ROS
#include "control/ros/bag.h"
#endif

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter predicates SCENE [--ground-truth] --out DIR [--config FILE] [--view-px N]\n"
    "                            [--seed N] [--no-noise] [--seg-config FILE] [--true-ids]\n"
    "       declutter predicates --bag FILE.bag [--frame K] [--base-frame F] --out DIR [--config FILE]\n"
    "                            [--seg-config FILE] [--view-px N]\n"
    "\n"
    "Computes the symbolic state of a scene file (thesis §3.3): the facts on, block_grasp and\n"
    "block_dir with the check behind each, the push lengths and costs, and prints them.\n"
    "Self-facts: (block_grasp o o) = o cannot be grasped at all (too wide or too low);\n"
    "(block_dir o o dK) = pushing o along dK would leave it off the table.\n"
    "\n"
    "options:\n"
    "  --ground-truth   build the tabletop scene from the scene's true shapes and poses\n"
    "                   (sim/ground_truth.h). Without it: render the scene's synthetic Kinect frame\n"
    "                   (arm at home) and segment it (perception/tabletop.h), as `declutter perceive`.\n"
    "  --bag FILE.bag   instead of a scene: frame --frame K (default 0) of a bag recorded by\n"
    "                   `declutter run --backend ros --bag` (needs ROS; see `declutter perceive --help`),\n"
    "                   segmented as the executor did; objects are named by the segmentation's ids\n"
    "  --seed N         Kinect noise seed (depth path; default 0)\n"
    "  --no-noise       render without the Kinect noise model (depth path)\n"
    "  --seg-config F   segmentation parameters (JSON, perception SegmentationConfig; depth path)\n"
    "  --true-ids       depth path: name each segment matched to a true object (IoU >= 0.7) after\n"
    "                   that object's scene id; unmatched segments get ids from 1000 (default: the\n"
    "                   pipeline's own ids 0..n-1)\n"
    "  --out DIR        write DIR/facts.txt (the listing), DIR/problem.pddl (the PDDL problem)\n"
    "                   and DIR/top_view.png; DIR is created if missing (required)\n"
    "  --config FILE    predicate parameters (JSON, planning/predicates.h PredicateConfig;\n"
    "                   default: the built-in thesis values)\n"
    "  --view-px N      top view image size, N x N pixels (default 800; also written as top_view.svg)\n"
    "\n"
    "top view (x of the robot base up, y to the left): the table hull, each object's footprint\n"
    "with its name, its grasp (the open gripper's outline: green, red when blocked), and its four\n"
    "push arrows (dir1..dir4) from the pusher's start, labelled with the push length in cm; red\n"
    "when blocked, labelled with the blockers ('T' = off the table).\n"
    "\n"
    "exit codes: 0 ok, 8 perception failed (no table in the frame; depth path), 2 bad input (scene,\n"
    "config, options), 1 internal error.\n"
    "\n"
    "example:\n"
    "  declutter predicates scenes/thesis_fig1_5.json --ground-truth --out /tmp/pred\n"
    "  declutter predicates scenes/stack.json --seed 3 --true-ids --out /tmp/pred_depth\n";

int RunPredicates(const std::vector<std::string>& tokens) {
  Args args(tokens,
            {{"ground-truth", false}, {"out", true}, {"config", true}, {"view-px", true}, {"seed", true},
             {"no-noise", false}, {"seg-config", true}, {"true-ids", false}, {"bag", true}, {"frame", true},
             {"base-frame", true}},
            "predicates");
  const bool from_bag = args.Has("bag");
  if (from_bag) {
    args.RequirePositional(0, "no scene file with --bag");
    for (const char* o : {"ground-truth", "seed", "no-noise", "true-ids"})
      if (args.Has(o)) throw BadInput(std::string("predicates: --") + o + " is for a scene file, not for --bag");
  } else {
    args.RequirePositional(1, "one scene file");
    for (const char* o : {"frame", "base-frame"})
      if (args.Has(o)) throw BadInput(std::string("predicates: --") + o + " reads a bag: give --bag FILE with it");
  }
  const std::string out = args.RequiredStr("out");
  const int view_px = static_cast<int>(args.IntInRange("view-px", 800, 100, 4000));
  planning::PredicateConfig config;
  if (args.Has("config")) {
    const std::string path = args.Str("config", "");
    config = LoadConfigFile<planning::PredicateConfig>(path);
  }
  const sim::Scene scene = from_bag ? sim::Scene() : sim::LoadScene(args.positional()[0]);
  perception::TabletopScene tabletop;
  if (from_bag) {
#ifdef DECLUTTER_WITH_ROS
    const std::string bag = args.Str("bag", "");
    std::filesystem::create_directories(out);
    const std::string scratch = out + "/bag_messages";
    const std::vector<perception::DepthFrame> frames =
        control::ReadBagFrames(bag, scratch, control::kSensedPointsTopic, control::kSensedCameraInfoTopic,
                               args.Str("base-frame", "base_link"));
    std::error_code ec;
    std::filesystem::remove_all(scratch, ec);
    const long k = args.IntInRange("frame", 0, 0, static_cast<long>(frames.size()) - 1);
    const perception::SegmentationConfig seg = args.Has("seg-config")
                                                   ? LoadConfigFile<perception::SegmentationConfig>(args.Str("seg-config", ""))
                                                   : perception::SegmentationConfig{};
    const perception::SegmentationResult r = perception::SegmentTabletop(frames[k], seg);
    if (r.status != perception::PerceptionStatus::kOk) {
      std::fprintf(stderr, "declutter predicates: perception failed on frame %ld of %s: %s: %s\n", k, bag.c_str(),
                   perception::ToString(r.status), r.message.c_str());
      return static_cast<int>(ExitCode::kInternalError);
    }
    tabletop = r.scene;
    std::printf("perception: frame %ld of %s (%zu frames): %zu objects\n", k, bag.c_str(), frames.size(),
                tabletop.objects.size());
#else
    std::fprintf(stderr, "predicates: --bag needs a build with ROS (tools/setup.sh installs it)\n");
    return static_cast<int>(ExitCode::kUnavailable);
#endif
  } else if (args.Has("ground-truth")) {
    tabletop = sim::GroundTruthTabletopScene(scene);
  } else {
    sim::KinectConfig kinect;
    if (args.Has("no-noise")) kinect.noise.enabled = false;
    const perception::SegmentationConfig seg = args.Has("seg-config")
                                                   ? LoadConfigFile<perception::SegmentationConfig>(args.Str("seg-config", ""))
                                                   : perception::SegmentationConfig{};
    const PerceptionRun run = RunPerception(scene, args.Seed("seed", 0), kinect, seg);
    if (run.result.status != perception::PerceptionStatus::kOk) {
      std::fprintf(stderr, "declutter predicates: perception failed: %s: %s\n", perception::ToString(run.result.status),
                   run.result.message.c_str());
      return static_cast<int>(ExitCode::kPerceptionFailed);
    }
    tabletop = run.result.scene;
    const auto& e = run.evaluation;
    std::printf("perception: %d objects found, %d true, %d matched (mean IoU %.3f)\n", e.found_objects, e.true_objects,
                e.matched_objects, e.mean_iou);
    if (args.Has("true-ids")) {
      for (std::size_t i = 0; i < tabletop.objects.size(); ++i) tabletop.objects[i].id = ObjectId(1000 + static_cast<int>(i));
      std::set<int> named;  // a segment that is the best match of two objects keeps one name
      for (const auto& m : e.objects)
        if (m.matched && m.best_segment >= 0 && named.insert(m.best_segment).second)
          tabletop.objects[m.best_segment].id = m.true_id;
    }
  }
  const planning::GripperModel gripper(DefaultGripperDimensions());
  const planning::SymbolicState st = planning::ComputeSymbolicState(tabletop, gripper, config);
  const std::string listing = planning::FormatState(st);
  std::printf("%s", listing.c_str());
  std::filesystem::create_directories(out);
  WriteTextFile(out + "/facts.txt", listing);
  WriteTextFile(out + "/problem.pddl", planning::WriteProblemPddl(planning::ToProblem(st, scene.name.empty() ? "table_clearing" : scene.name)));
  planning::TopViewOptions view;
  view.font_px = 14;
  WritePngRgb(out + "/top_view.png", planning::DrawStateTopView(tabletop, st, gripper, view_px, view_px, view));
  {
    Canvas svg = Canvas::Svg(out + "/top_view.svg", view_px, view_px);
    planning::DrawStateTopView(tabletop, st, gripper, &svg, 0, 0, view_px, view_px, view);
    svg.Finish();
  }
  std::printf("wrote %s/facts.txt, %s/problem.pddl, %s/top_view.png, %s/top_view.svg\n", out.c_str(), out.c_str(),
              out.c_str(), out.c_str());
  return 0;
}

const bool kRegistered =
    RegisterCommand({"predicates", "symbolic state (facts with reasons) of a scene, with a top view", kHelp, &RunPredicates});

}  // namespace
}  // namespace declutter::tools
