// `declutter scene generate|check`: seeded clutter scenes and scene-file validation.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/world_spec.h"
#include "sim/scene_generator.h"
#include "sim/scene_geometry.h"
#include "sim/scene_io.h"
#include "sim/world.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter scene generate --objects N --seed S -o FILE [--object-set SET] [--unreachable K]\n"
    "                                [--config FILE]\n"
    "       declutter scene check FILE\n"
    "\n"
    "generate  Makes a random clutter scene and writes it as a scene file (format: README \"Scene files\").\n"
    "          The default object set: boxes with sides drawn continuously over 3-15 cm (a fifth of the\n"
    "          objects wider than the gripper's opening both ways, the rest narrower, many near it),\n"
    "          cylinders r 1.5-5 cm, h 4-12 cm; most placed 0-3 cm from an earlier one, some stacked on\n"
    "          another; centres 0.3-0.8 m from the J1 axis. The thesis set: the thesis' lab objects (6 x 15\n"
    "          x 6 cm boxes, 8 cm cubes, ...) in touching rows and tight clusters, a box on a box, boxes on\n"
    "          a side face. Then settled in the MuJoCo world (arm at home), objects that fell, toppled or\n"
    "          kept moving re-placed. Each object is marked removable or not (its narrow side fits the\n"
    "          gripper). The same seed gives a byte-identical file.\n"
    "  --object-set SET default (the generic mix) | thesis (the thesis' lab objects)\n"
    "  --objects N      number of objects, 1..20 (default 6)\n"
    "  --seed S         random seed, a non-negative integer (default 1)\n"
    "  -o, --output FILE  where to write the scene (required)\n"
    "  --unreachable K  K of the N objects go on the table beyond the arm's reach (>= 0.9 m from J1;\n"
    "                   default 0)\n"
    "  --config FILE    JSON file with sim::GeneratorConfig fields (sim/scene_generator.h) overriding\n"
    "                   the defaults; --objects and --unreachable override it in turn\n"
    "\n"
    "check     Loads and validates a scene file (unknown keys, types, sizes, duplicate ids, objects off\n"
    "          the table or interpenetrating by more than 1 mm) and prints a summary: each object's\n"
    "          shape, size, position, what it rests on, its nearest neighbour and the gap to it, its\n"
    "          distance from the J1 axis, and whether it is removable (its narrow side fits the gripper).\n"
    "\n"
    "exit codes: 0 ok, 2 bad input (the message names the file and the JSON path of the bad field),\n"
    "            4 the generator could not place or settle every object within its bounds\n"
    "\n"
    "examples:\n"
    "  declutter scene generate --objects 6 --seed 1 -o scene.json\n"
    "  declutter scene generate --objects 10 --seed 7 --unreachable 2 -o far.json\n"
    "  declutter scene generate --objects 5 --seed 3 --object-set thesis -o lab.json\n"
    "  declutter scene check scenes/thesis_fig1_5.json\n";

std::string Size(const sim::SceneObject& o) {
  char buf[96];
  if (o.shape == sim::ShapeType::kBox) {
    std::snprintf(buf, sizeof buf, "box %.3f x %.3f x %.3f", o.size_m.x(), o.size_m.y(), o.size_m.z());
  } else {
    std::snprintf(buf, sizeof buf, "cylinder r %.3f h %.3f", o.radius_m, o.height_m);
  }
  return buf;
}

void PrintSummary(const sim::Scene& scene, const std::string& path) {
  std::printf("scene \"%s\" (%s): %zu object(s)\n", scene.name.c_str(), path.c_str(), scene.objects.size());
  const TableSpec& t = scene.world.table;
  std::printf("table: %.2f x %.2f m, centre (%.3f, %.3f), top z = %.3f m\n", t.size_m.x(), t.size_m.y(), t.center_m.x(),
              t.center_m.y(), t.top_z_m);
  if (!scene.generator.is_null()) std::printf("generator: %s\n", scene.generator.dump().c_str());
  if (scene.objects.empty()) return;
  const sim::SimWorld world(scene);
  const std::vector<sim::Support> supports = sim::FindSupports(world);
  const std::vector<sim::Neighbour> nn = sim::NearestNeighbours(world, 0.10);
  std::printf("%4s  %-30s  %-24s  %6s  %-14s  %-16s  %6s  %s\n", "id", "shape and size [m]", "position [m]", "mass", "rests on",
              "nearest (gap)", "r_J1", "notes");
  const GripperDimensions gripper = DefaultGripperDimensions();
  int wide = 0, far = 0, stacked = 0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const sim::SceneObject& o = scene.objects[i];
    std::string on;
    if (supports[i].on_table) on = "table";
    for (int k : supports[i].on_objects) on += (on.empty() ? "" : "+") + std::to_string(scene.objects[k].id.value());
    if (supports[i].in_bin) on += on.empty() ? "bin" : "+bin";
    if (on.empty()) on = "nothing";
    if (!supports[i].on_objects.empty()) ++stacked;
    char pos[64], near[48];
    std::snprintf(pos, sizeof pos, "(%.3f, %.3f, %.3f)", o.position_m.x(), o.position_m.y(), o.position_m.z());
    if (nn[i].index >= 0) {
      std::snprintf(near, sizeof near, "%d (%.1f mm)", scene.objects[nn[i].index].id.value(), 1000 * std::max(0.0, nn[i].gap_m));
    } else {
      std::snprintf(near, sizeof near, "none < 100 mm");
    }
    const double r = o.position_m.head<2>().norm();
    std::string notes;
    if (!sim::IsRemovable(o, gripper)) {
      char why[96];
      std::snprintf(why, sizeof why, "not removable (narrow side %.3f m) ", sim::NarrowHorizontalSideM(o));
      notes += why;
      ++wide;
    }
    if (r > 0.85) {
      notes += "beyond reach";
      ++far;
    }
    std::printf("%4d  %-30s  %-24s  %6.3f  %-14s  %-16s  %6.3f  %s\n", o.id.value(), Size(o).c_str(), pos, o.mass_kg,
                on.c_str(), near, r, notes.c_str());
  }
  std::printf("resting on another object: %d, not removable (narrow side > opening %.3f m - fit clearance %.3f m): %d, "
              "beyond reach (> 0.85 m): %d\n",
              stacked, gripper.opening_width_m, gripper.grasp_fit_clearance_m, wide, far);
}

int RunGenerate(const std::vector<std::string>& tokens) {
  std::vector<std::string> t = tokens;
  for (std::string& s : t) {
    if (s == "-o") s = "--output";
  }
  const Args args(t, {{"objects"}, {"seed"}, {"output"}, {"unreachable"}, {"config"}, {"object-set"}}, "scene generate");
  args.RequirePositional(0, "no positional arguments");
  sim::GeneratorConfig config =
      sim::GeneratorDefaults(sim::ObjectSetFromString(args.Str("object-set", "default"), "declutter scene generate --object-set"));
  if (args.Has("config")) {
    const std::string path = args.Str("config", "");
    config = sim::GeneratorConfigOverSet(LoadJsonFile(path), path, config);
  }
  config.num_objects = static_cast<int>(args.IntInRange("objects", config.num_objects, 1, 20));
  config.num_unreachable = static_cast<int>(args.IntInRange("unreachable", config.num_unreachable, 0, config.num_objects));
  const std::uint64_t seed = args.Seed("seed", 1);
  const std::string out = args.RequiredStr("output");
  const sim::GeneratorResult r = sim::GenerateScene(config, seed, DefaultWorldSpec());
  if (!r.complete) {
    std::fprintf(stderr, "declutter scene generate: %s (seed %llu); nothing written\n", r.message.c_str(),
                 static_cast<unsigned long long>(seed));
    return static_cast<int>(ExitCode::kTimeout);
  }
  sim::SaveScene(r.scene, out);
  std::fprintf(stderr, "declutter scene generate: %d object(s), %d settling round(s), %d re-placed; wrote %s\n",
               static_cast<int>(r.scene.objects.size()), r.rounds, r.replaced, out.c_str());
  return 0;
}

int RunCheck(const std::vector<std::string>& tokens) {
  const Args args(tokens, {}, "scene check");
  args.RequirePositional(1, "one scene file");
  const std::string path = args.positional()[0];
  const sim::Scene scene = sim::LoadScene(path);
  PrintSummary(scene, path);
  std::printf("ok: %s is valid\n", path.c_str());
  return 0;
}

int RunScene(const std::vector<std::string>& tokens) {
  if (tokens.empty()) throw BadInput("declutter scene: expected 'generate' or 'check' (see 'declutter scene --help')");
  const std::vector<std::string> rest(tokens.begin() + 1, tokens.end());
  if (tokens[0] == "generate") return RunGenerate(rest);
  if (tokens[0] == "check") return RunCheck(rest);
  throw BadInput("declutter scene: unknown subcommand '" + tokens[0] + "' (expected 'generate' or 'check')");
}

const bool kRegistered = RegisterCommand({"scene", "generate a random clutter scene, or check a scene file", kHelp, &RunScene});

}  // namespace
}  // namespace declutter::tools
