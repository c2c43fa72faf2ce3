// `declutter run` and `declutter replay`: one full clearing episode against the simulator (or a
// real robot), recorded in an episode directory; and its exact re-run.

#include <cstdio>
#include <memory>
#include <string>

#include "common/error.h"
#include "common/hash.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "control/executor.h"
#include "control/kinematics.h"
#include "sim/kinect.h"
#include "sim/rollout_video.h"
#include "sim/scene_generator.h"
#include "sim/scene_io.h"
#include "sim/sim_backend.h"
#include "sim/sim_ground_truth.h"
#include "sim/world.h"
#include "tools/cli.h"
#include "tools/episode_output.h"
#include "tools/episode_seed.h"
#include "tools/planner_check.h"
#include "tools/sim_episode.h"
#ifdef DECLUTTER_WITH_ROS
#include "control/ros/ros_backend.h"
#include "control/ros/markers.h"
#include "control/ros/bag.h"
#include "control/ros/ros_node.h"
#endif

namespace declutter::tools {
namespace {

constexpr const char* kRunHelp =
    "usage: declutter run (--scene FILE | --random N --seed S) [options]\n"
    "       declutter run --backend ros --config ROBOT.json [options]\n\n"
    "Runs one clearing episode in the simulator, headless: sense (synthetic Kinect) -> segment ->\n"
    "predicates -> plan -> IK backtracking -> execute the first action -> sense again, until the\n"
    "table is clear or a stop rule fires (cleared means the simulator's ground truth agrees: an\n"
    "empty table seen while objects remain ends as missed_objects). One line per step goes to stderr\n"
    "as it happens (step, action, plan cost, rung, stage times, disturbed objects; --quiet silences\n"
    "it), the summary to stdout. Everything is recorded in the output directory:\n"
    "episode.json (the config as given and every field in effect, their hash, scene, seeds, build\n"
    "revision, every step's facts, plans, chosen action, timings and outcome, the metrics),\n"
    "step_NNN.pddl, and with --images the per-step camera and top views and contact_sheet.png.\n\n"
    "options:\n"
    "  --scene FILE          scene file (see scenes/)\n"
    "  --random N            a random settled scene of N objects (1..20) ...\n"
    "  --seed S              ... generated with seed S; S also seeds the sensor noise (default 0)\n"
    "  --object-set SET      with --random: default (the generic mix: sizes drawn continuously, narrow\n"
    "                        sides 3-15 cm, many near the gripper's 7 cm opening) | thesis (the thesis'\n"
    "                        lab objects, e.g. 6 x 15 x 6 cm boxes and 8 cm cubes, in small clusters)\n"
    "  --too-wide F          with --random and the default set: share of objects whose narrow side is\n"
    "                        drawn above the gripper's opening, which no action removes (0..1, default 0.2)\n"
    "  --planner P           builtin (default) | fast-downward (an installed Fast Downward, see\n"
    "                        --fast-downward; its version and configuration go into episode.json)\n"
    "  --search A            astar (default, optimal) | gbfs | anytime; with fast-downward:\n"
    "                        astar(lmcut()) | lama-first | seq-sat-lama-2011\n"
    "  --fast-downward PATH  the fast-downward.py to run (default: $DECLUTTER_FAST_DOWNWARD, then\n"
    "                        fast-downward.py or fast-downward on PATH); none found: exit 6\n"
    "  --perception M        depth (default: segment the Kinect frame) | ground-truth\n"
    "  --push M              until-graspable (default) | fixed | off (grasp only)\n"
    "  --max-actions K       action budget (default 3 x objects + 5)\n"
    "  --config FILE         with --backend sim: the executor config JSON (`declutter config executor`\n"
    "                        lists its fields, --defaults writes them; the options above override it);\n"
    "                        with --backend ros: the robot's RosBackend configuration (see below)\n"
    "  --executor-config FILE  the executor config JSON with either backend (with --backend sim the\n"
    "                        same as --config: give one of them)\n"
    "  --out DIR             output directory (default episodes/<scene name or random_N_seed_S>)\n"
    "  --images              write per-step images (step_NNN_tile.png, step_NNN_top.svg) and\n"
    "                        contact_sheet.png\n"
    "  --video               write episode.mp4: a third-person view of the episode rendered from the\n"
    "                        simulation trace at 10 frames per simulated second, the action as a\n"
    "                        caption, the Kinect view inset (H.264; needs ffmpeg; --backend sim only)\n"
    "  --quiet               no per-step progress lines on stderr\n"
    "  --noise off           clean depth instead of the Kinect noise model (overrides the Kinect\n"
    "                        config's noise.enabled)\n"
    "  --kinect-config FILE  the synthetic Kinect's configuration (intrinsics, renderer, noise model,\n"
    "                        rgb, labels; the record's \"kinect\" has every field), used by replay too\n"
    "  --generator-config FILE  with --random: the scene generator's configuration (the fields of\n"
    "                        `declutter scene generate --config`), over the object set's defaults; N and\n"
    "                        --too-wide override it\n"
    "  --backend B           sim (default) | ros: the same loop on a real robot (or on `declutter\n"
    "                        sim-bridge`) through RosBackend; needs --config FILE, the RosBackend\n"
    "                        configuration (topics, joint names, limits, tolerances, time-outs, home pose,\n"
    "                        camera calibration, ROS master: control/ros/wam_ros.json holds the defaults,\n"
    "                        README \"Running on the real robot\"); no ground truth, so no removal\n"
    "                        metrics; --scene, --random, --seed and --noise belong to the simulator\n"
    "                        (give them to `declutter sim-bridge`)\n"
    "  --ros-config FILE     with --backend ros: the same as --config\n"
    "  --bag FILE.bag        with --backend ros: record the episode's inputs with rosbag (the frames\n"
    "                        perceived, joint states, arm and gripper commands, CameraInfo, /tf,\n"
    "                        /tf_static, the markers); `declutter perceive --bag` reads its frames again\n"
    "  NAME:=VALUE           with --backend ros: ROS arguments for its node (__name:=other, topic\n"
    "                        remappings /joint_states:=/wam/joint_states, as roslaunch passes them)\n"
    "  with --backend ros the executor also publishes a visualization_msgs/MarkerArray per step on the\n"
    "  configuration's markers_topic (default /declutter/markers; launch/declutter.rviz shows it)\n\n"
    "fallback ladder: where the predicates as configured leave no plan (a dense cluster), each step\n"
    "plans again with looser tolerances before it gives up: rung 1 lets a grasp pass a neighbour\n"
    "without clearance and a push drive 1.5 cm deeper into one than it already is, rung 2 3 cm\n"
    "(executor config \"relaxations\"; [] turns the ladder off). Such actions are counted as\n"
    "relaxed_actions and marked in the images.\n\n"
    "exit codes: 0 table cleared; 3 objects left (no plan, repeated layout, missed objects); 4 a budget\n"
    "            ran out (action budget --max-actions, wall or simulated time); 5 backend failure (physics\n"
    "            blow-up; with --backend ros also: no master, no joint states, the master went away, no\n"
    "            frame); 8 perception failed (no table in view, no valid depth, a malformed frame from the\n"
    "            sensor: recorded as outcome perception_failed); 2 bad input; 6 --backend ros in a build\n"
    "            without ROS; 1 internal error\n\n"
    "examples:\n"
    "  declutter run --random 6 --seed 1 --images --out episodes/demo\n"
    "  declutter run --scene scenes/thesis_fig1_5.json --perception ground-truth\n"
    "  declutter run --backend ros --config robot.json --executor-config fast_motions.json --out episodes/real\n";

constexpr const char* kReplayHelp =
    "usage: declutter replay DIR/episode.json [--out DIR]\n\n"
    "Re-runs a recorded episode with this binary and the recorded configuration, scene and seeds,\n"
    "and reports whether it reproduced exactly (same actions, plans, outcome and metrics) or where it\n"
    "first diverged. The re-run is written to --out (default: a sibling directory DIR.replay).\n"
    "exit codes: 0 reproduced, 7 diverged, 2 bad input.\n";

int ExitCodeFor(control::EpisodeOutcome outcome) {
  switch (outcome) {
    case control::EpisodeOutcome::kCleared: return static_cast<int>(ExitCode::kOk);
    case control::EpisodeOutcome::kWallTimeBudget:
    case control::EpisodeOutcome::kSimTimeBudget:
    case control::EpisodeOutcome::kActionBudget: return static_cast<int>(ExitCode::kTimeout);
    case control::EpisodeOutcome::kBackendFailure: return static_cast<int>(ExitCode::kBackendFailure);
    case control::EpisodeOutcome::kPerceptionFailed: return static_cast<int>(ExitCode::kPerceptionFailed);
    default: return static_cast<int>(ExitCode::kNoPlan);  // no plan, repeated layout, objects missed
  }
}

// One progress line on stderr for the step just recorded (`declutter run` without --quiet).
void PrintStepLine(const control::EpisodeRecord& record) {
  if (record.steps.empty()) return;
  const nlohmann::json& sj = record.steps.back();
  std::string line = "step " + std::to_string(sj.value("index", 0)) + ": ";
  if (sj.contains("action")) {
    line += sj["action"].get<std::string>();
  } else if (sj.contains("no_plan")) {
    line += "no plan";
  } else {
    line += "no action";
  }
  char buf[96];
  if (sj.contains("plan_cost")) {
    std::snprintf(buf, sizeof buf, "  cost %g", sj.value("plan_cost", 0.0));
    line += buf;
  }
  if (sj.contains("relaxation")) line += "  rung " + std::to_string(sj["relaxation"].value("rung", 0));
  line += " |";
  for (const auto& [key, label] : std::vector<std::pair<const char*, const char*>>{{"sense_s", "sense"},
                                                                                   {"segmentation_s", "segment"},
                                                                                   {"predicates_s", "predicates"},
                                                                                   {"planning_s", "plan"},
                                                                                   {"motion_s", "motion"},
                                                                                   {"execution_s", "execute"}}) {
    if (!sj.contains(key)) continue;
    std::snprintf(buf, sizeof buf, " %s %.2f s", label, sj.value(key, 0.0));
    line += buf;
  }
  if (sj.contains("grasp_succeeded") && sj["grasp_succeeded"].is_boolean())
    line += sj["grasp_succeeded"].get<bool>() ? " | in the bin" : " | not in the bin";
  if (sj.contains("disturbed") && sj["disturbed"].is_array() && !sj["disturbed"].empty()) {
    line += " | disturbed";
    for (const auto& d : sj["disturbed"]) {
      std::snprintf(buf, sizeof buf, " #%d (%.0f mm)", d.value("id", -1), 1000 * d.value("moved_m", 0.0));
      line += buf;
    }
  }
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

// Runs one episode and writes its directory; returns the outcome and fills `*record`.
control::EpisodeOutcome RunEpisode(const EpisodeSpec& spec, const EpisodeOutputOptions& output,
                                   const std::string& command_line, control::EpisodeRecord* record, bool quiet = true) {
  SimEpisode episode(spec, output, command_line);
  if (!quiet)
    episode.on_step = [](const control::EpisodeRecord& r, const control::StepArtifacts& a) {
      if (a.state) PrintStepLine(r);
    };
  const control::EpisodeOutcome outcome = episode.Run();
  const std::string video = episode.Finish();
  if (!video.empty()) std::fprintf(stderr, "%s\n", video.c_str());
  *record = episode.record();
  return outcome;
}

// The same loop on a robot behind ROS (RosBackend): no ground truth, so no removal metrics.
control::EpisodeOutcome RunRosEpisode(const std::string& ros_config, const std::string& bag_path, const EpisodeSpec& spec,
                                      const EpisodeOutputOptions& output, const std::string& command_line,
                                      control::EpisodeRecord* record) {
#ifdef DECLUTTER_WITH_ROS
  const control::RosBackendConfig ros = LoadConfigFile<control::RosBackendConfig>(ros_config);  // BadInput: exit code 2
  record->header = {{"format", "declutter-episode-1"}, {"build_revision", BuildRevision()}, {"command", command_line},
                    {"backend", "ros"}, {"ros_config", ros_config}, {"ros_effective_config", ConfigToJson(ros)},
                    {"images", output.images}, {"config", spec.config_json}, {"effective_config", ConfigToJson(spec.config)},
                    {"config_hash", EpisodeConfigHash(ConfigToJson(spec.config), {{"ros", ConfigToJson(ros)}})}};
  EpisodeWriter writer(output);
  try {
    control::RosBackend backend(ros);
    const control::Kinematics kinematics;
    control::Executor executor(&backend, nullptr, &kinematics, DefaultWorldSpec(), spec.config);
    std::unique_ptr<control::BagRecorder> bag;
    if (!bag_path.empty()) {
      std::vector<std::string> topics = {control::kSensedPointsTopic, control::kSensedCameraInfoTopic,
                                         ros.joint_states_topic, ros.arm_command_topic, ros.gripper_command_topic,
                                         ros.camera_info_topic, "/tf", "/tf_static"};
      if (!ros.markers_topic.empty()) topics.push_back(ros.markers_topic);
      bag = std::make_unique<control::BagRecorder>(bag_path, topics, control::RosMasterUri(), ros.connect_timeout_s);
      record->header["bag"] = bag_path;
    }
    std::unique_ptr<control::StepMarkerPublisher> markers;
    if (!ros.markers_topic.empty())
      markers = std::make_unique<control::StepMarkerPublisher>(ros.markers_topic, ros.base_frame);
    executor.on_step = [&](const control::EpisodeRecord& r, const control::StepArtifacts& a) {
      if (markers) markers->OnStep(a);  // before the record is written: RViz sees the step as it ends
      writer.OnStep(r, a);
    };
    const control::EpisodeOutcome outcome = executor.Run(record);
    if (bag) bag->Stop();
    writer.Finish(*record);
    return outcome;
  } catch (const BadInput&) {
    throw;
  } catch (const Error& e) {
    // The robot's side failed (no master, no joint states, the master went away, no frame): a backend
    // failure, recorded with what happened so far (RunRun prints metrics.error).
    record->outcome = control::ToString(control::EpisodeOutcome::kBackendFailure);
    record->metrics["error"] = e.what();
    writer.Finish(*record);
    return control::EpisodeOutcome::kBackendFailure;
  }
#else
  (void)ros_config, (void)bag_path, (void)spec, (void)output, (void)command_line, (void)record;
  throw Error("declutter run --backend ros: built without ROS");  // RunRun checks first
#endif
}

// Applies the CLI options on top of a config JSON (options win).
nlohmann::json MergeOptions(nlohmann::json config, const Args& args) {
  for (const char* key : {"planner", "search", "perception", "push"})
    if (args.Has(key)) config[key] = args.Str(key, "");
  if (args.Has("fast-downward")) config["fast_downward_path"] = args.Str("fast-downward", "");
  if (args.Has("max-actions")) config["max_actions"] = args.IntInRange("max-actions", 0, 1, 1000);
  return config;
}

// run's checks of option combinations, before anything is read (the first that fails throws BadInput).
void CheckRunOptions(const Args& args, const std::string& backend) {
  if (backend == "sim" && args.Has("scene") == args.Has("random"))
    throw BadInput("declutter run: give exactly one of --scene FILE and --random N (see 'declutter run --help')");
  if (args.Has("too-wide") && !args.Has("random"))
    throw BadInput("declutter run: --too-wide shapes a --random scene; give --random N with it");
  if (args.Has("object-set") && !args.Has("random"))
    throw BadInput("declutter run: --object-set chooses the objects of a --random scene; give --random N with it");
  if (args.Has("generator-config") && !args.Has("random"))
    throw BadInput("declutter run: --generator-config shapes a --random scene; give --random N with it");
  if (backend == "ros" && (args.Has("scene") || args.Has("random") || args.Has("seed") || args.Has("noise") ||
                           args.Has("kinect-config")))
    throw BadInput("declutter run: --backend ros runs on the robot's table; --scene, --random, --seed, --noise and "
                   "--kinect-config are for the simulator (give them to `declutter sim-bridge`)");
}

// --config: the executor's config with the simulator, the robot's RosBackend config with ros
// (issue 9's `declutter run --backend ros --config FILE`); --ros-config is its older name.
void RunConfigPaths(const Args& args, const std::string& backend, std::string* ros_config, std::string* executor_config) {
  if (backend == "ros") {
    if (args.Has("config") && args.Has("ros-config"))
      throw BadInput("declutter run: --ros-config is another name for --config with --backend ros: give one of them");
    if (!args.Has("config") && !args.Has("ros-config"))
      throw BadInput("declutter run: --backend ros needs --config FILE, the RosBackend configuration "
                     "(control/ros/wam_ros.json holds the defaults)");
    *ros_config = args.Has("config") ? args.Str("config", "") : args.Str("ros-config", "");
    *executor_config = args.Str("executor-config", "");
  } else {
    if (args.Has("ros-config")) throw BadInput("declutter run: --ros-config needs --backend ros");
    if (args.Has("bag")) throw BadInput("declutter run: --bag records a robot's episode over ROS: it needs --backend ros");
    if (args.Has("config") && args.Has("executor-config"))
      throw BadInput("declutter run: with --backend sim --executor-config is another name for --config: give one of them");
    *executor_config = args.Has("config") ? args.Str("config", "") : args.Str("executor-config", "");
  }
}

// The episode's scene into `spec` (from --scene, or generated for --random with spec->seed; none with
// --backend ros); returns the episode's name (the default --out is episodes/NAME).
std::string RunScene(const Args& args, const std::string& backend, EpisodeSpec* spec) {
  std::string name = "ros";
  if (backend == "ros") {
    // The real table: no scene file.
  } else if (args.Has("scene")) {
    spec->scene = sim::LoadScene(args.Str("scene", ""));
    name = spec->scene.name.empty() ? "scene" : spec->scene.name;
  } else {
    const sim::ObjectSet set = sim::ObjectSetFromString(args.Str("object-set", "default"), "declutter run --object-set");
    if (set == sim::ObjectSet::kThesis && args.Has("too-wide"))
      throw BadInput("declutter run: --too-wide shapes the default object set; the thesis set has its own objects");
    sim::GeneratorConfig gen = sim::GeneratorDefaults(set);
    if (args.Has("generator-config")) {
      const std::string path = args.Str("generator-config", "");
      gen = sim::GeneratorConfigOverSet(LoadJsonFile(path), path, gen);
    }
    gen.num_objects = static_cast<int>(args.IntInRange("random", 6, 1, 20));
    gen.too_wide_fraction = args.Double("too-wide", gen.too_wide_fraction);
    if (!(gen.too_wide_fraction >= 0 && gen.too_wide_fraction <= 1))
      throw BadInput("declutter run: --too-wide must be in [0, 1] (got " + args.Str("too-wide", "") + ")");
    const sim::GeneratorResult generated = sim::GenerateScene(gen, spec->seed, DefaultWorldSpec());
    if (!generated.complete) std::fprintf(stderr, "declutter run: note: %s\n", generated.message.c_str());
    spec->scene = generated.scene;
    name = std::string(set == sim::ObjectSet::kThesis ? "thesis_" : "random_") + std::to_string(gen.num_objects) + "_seed_" +
           std::to_string(spec->seed);
    if (args.Has("too-wide")) name += "_too_wide_" + args.Str("too-wide", "");
  }
  return name;
}

// run's one-line result on stdout (and the failure's message on stderr).
void PrintRunResult(const control::EpisodeRecord& record, const EpisodeOutputOptions& output) {
  const auto& m = record.metrics;
  const int relaxed = m.value("relaxed_actions", 0);
  const std::string relaxed_note = relaxed > 0 ? ", " + std::to_string(relaxed) + " on a relaxed rung" : "";
  if (m.contains("removed")) {
    std::printf("%s: %s after %d actions (%d grasps, %d pushes%s); removed %d of %d objects (%d of %d removable); "
                "%d disturbances; %.1f s\n",
                output.dir.c_str(), record.outcome.c_str(), m.value("actions", 0), m.value("grasps", 0),
                m.value("pushes", 0), relaxed_note.c_str(), m.value("removed", 0), m.value("objects_start", 0),
                m.value("removed_removable", 0), m.value("removable_start", 0), m.value("disturbances", 0),
                m.value("wall_time_s", 0.0));
  } else {  // --backend ros: no ground truth
    std::printf("%s: %s after %d actions (%d grasps, %d pushes%s); %.1f s\n", output.dir.c_str(), record.outcome.c_str(),
                m.value("actions", 0), m.value("grasps", 0), m.value("pushes", 0), relaxed_note.c_str(),
                m.value("wall_time_s", 0.0));
  }
  std::printf("record: %s/episode.json%s\n", output.dir.c_str(), output.images ? " (images: contact_sheet.png)" : "");
  // Why a backend or perception failure ended the episode (also in the record's metrics.error).
  if (m.contains("error") && m["error"].is_string())
    std::fprintf(stderr, "declutter run: %s: %s\n", record.outcome.c_str(), m["error"].get<std::string>().c_str());
}

int RunRun(const std::vector<std::string>& all_tokens) {
  std::vector<std::string> tokens = all_tokens;
  const std::vector<std::string> ros_args = TakeRosArguments(&tokens);
  Args args(tokens,
            {{"scene"}, {"random"}, {"seed"}, {"planner"}, {"search"}, {"perception"}, {"push"}, {"max-actions"},
             {"config"}, {"executor-config"}, {"out"}, {"images", false}, {"video", false}, {"noise"}, {"backend"},
             {"ros-config"}, {"too-wide"}, {"object-set"}, {"fast-downward"}, {"quiet", false}, {"kinect-config"},
             {"generator-config"}, {"bag"}},
            "run");
  args.RequirePositional(0, "no positional arguments");
  const std::string backend = args.Choice("backend", "sim", {"sim", "ros"});
#ifndef DECLUTTER_WITH_ROS
  if (backend == "ros") {
    std::fprintf(stderr, "declutter run: --backend ros needs a build with ROS (tools/setup.sh installs it)\n");
    return static_cast<int>(ExitCode::kUnavailable);
  }
#endif
  if (!ros_args.empty() && backend != "ros")
    throw BadInput("declutter run: '" + ros_args[0] + "' is a ROS argument: it needs --backend ros");
#ifdef DECLUTTER_WITH_ROS
  control::SetRosArguments(ros_args);  // remappings and __name for the node RosBackend starts
#endif
  CheckRunOptions(args, backend);
  std::string ros_config, executor_config;
  RunConfigPaths(args, backend, &ros_config, &executor_config);
  EpisodeSpec spec;
  spec.seed = args.Seed("seed", 0);
  if (args.Has("kinect-config")) {
    const std::string path = args.Str("kinect-config", "");
    spec.kinect = LoadConfigFile<sim::KinectConfig>(path);
  }
  // --noise off wins over the Kinect config's noise.enabled; without it the config's value stands.
  spec.noise = args.Has("noise") ? args.Choice("noise", "on", {"on", "off"}) == "on" : spec.kinect.noise.enabled;
  const std::string name = RunScene(args, backend, &spec);
  // The episode starts from the scene exactly as its record stores it (text round trip), so that
  // `declutter replay` starts from bit-identical poses.
  if (backend == "sim") {
    SetSceneFromRecordText(spec.scene, &spec);
  }
  nlohmann::json config_json = !executor_config.empty() ? LoadJsonFile(executor_config) : nlohmann::json::object();
  spec.config_json = MergeOptions(config_json, args);
  spec.config = ConfigFromJson<control::ExecutorConfig>(spec.config_json, !executor_config.empty() ? executor_config : "options");
  if (const std::string missing = MissingPlannerMessage(spec.config.planner, spec.config.fast_downward_path); !missing.empty()) {
    std::fprintf(stderr, "declutter run: --planner fast-downward: %s\n", missing.c_str());
    return static_cast<int>(ExitCode::kUnavailable);
  }
  EpisodeOutputOptions output;
  output.dir = args.Str("out", "episodes/" + name);
  output.images = args.Has("images");
  output.video = args.Has("video");
  if (output.video && backend == "ros")
    throw BadInput("declutter run: --video renders the simulation trace; with --backend ros there is none");
  const bool quiet = args.Has("quiet");
  std::string command_line = "declutter run";
  for (const auto& t : tokens) command_line += " " + t;

  control::EpisodeRecord record;
  control::EpisodeOutcome outcome;
  if (backend == "ros") {
    outcome = RunRosEpisode(ros_config, args.Str("bag", ""), spec, output, command_line, &record);
  } else {
    outcome = RunEpisode(spec, output, command_line, &record, quiet);
  }
  PrintRunResult(record, output);
  return ExitCodeFor(outcome);
}

int RunReplay(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"out"}}, "replay");
  args.RequirePositional(1, "the episode.json to replay");
  const std::string path = args.positional()[0];
  const nlohmann::json recorded = LoadJsonFile(path);
  JsonReader r(recorded, path);
  EpisodeSpec spec;
  r.Required("seed", &spec.seed);
  r.Required("noise", &spec.noise);
  if (!r.Has("scene") || !r.Has("config")) r.Fail("scene", "the record has no scene or config: not an episode record");
  if (r.Has("kinect")) ReadConfig(r.Child("kinect"), &spec.kinect);
  spec.scene_json = recorded["scene"];
  spec.scene = sim::SceneFromJson(spec.scene_json, path + ": $.scene", DefaultWorldSpec());
  spec.config_json = recorded["config"];
  ReadConfig(r.Child("config"), &spec.config);
  std::string dir = path;
  const auto slash = dir.rfind('/');
  dir = slash == std::string::npos ? "." : dir.substr(0, slash);
  EpisodeOutputOptions output;
  output.dir = args.Str("out", dir + ".replay");
  output.images = recorded.value("images", false);  // the same work as the recorded run
  control::EpisodeRecord record;
  RunEpisode(spec, output, "declutter replay " + path, &record);
  const nlohmann::json replayed = record.ToJson();

  if (recorded.value("build_revision", std::string()) != BuildRevision())
    std::printf("note: recorded with build %s, replayed with %s\n", recorded.value("build_revision", std::string("?")).c_str(),
                BuildRevision().c_str());
  // Compare step by step: the chosen action, the plan and the facts; then the outcome.
  const auto& a = recorded["steps"];
  const auto& b = replayed["steps"];
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (const char* key : {"objects", "facts", "plan", "action", "truth_after"}) {
      const nlohmann::json va = a[i].value(key, nlohmann::json()), vb = b[i].value(key, nlohmann::json());
      if (va != vb) {
        std::printf("diverged at step %zu: %s differs\n  recorded: %s\n  replayed: %s\n", i, key, va.dump().substr(0, 400).c_str(),
                    vb.dump().substr(0, 400).c_str());
        return static_cast<int>(ExitCode::kMismatch);
      }
    }
  }
  if (a.size() != b.size() || recorded.value("outcome", std::string()) != replayed["outcome"].get<std::string>()) {
    std::printf("diverged: recorded %zu steps ending %s, replayed %zu steps ending %s\n", a.size(),
                recorded.value("outcome", std::string("?")).c_str(), b.size(), replayed["outcome"].get<std::string>().c_str());
    return static_cast<int>(ExitCode::kMismatch);
  }
  std::printf("reproduced exactly: %zu steps, outcome %s (re-run in %s)\n", a.size(),
              replayed["outcome"].get<std::string>().c_str(), output.dir.c_str());
  return 0;
}

const bool kRun = RegisterCommand({"run", "run one clearing episode in the simulator and record it", kRunHelp, &RunRun});
const bool kReplay = RegisterCommand({"replay", "re-run a recorded episode and check it reproduces", kReplayHelp, &RunReplay});

}  // namespace
}  // namespace declutter::tools
