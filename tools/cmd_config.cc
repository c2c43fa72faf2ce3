// `declutter config`: every config's fields (key, unit, default, valid values, meaning) from their
// one declaration (common/config_fields.h), the defaults as JSON, and a check of a config file.

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "common/error.h"
#include "common/json_reader.h"
#include "control/executor.h"
#include "control/ik.h"
#include "control/motion.h"
#include "perception/tabletop.h"
#include "planning/object_geometry.h"
#include "planning/predicates.h"
#include "sim/kinect.h"
#include "sim/scene_generator.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

struct ConfigEntry {
  const char* name;
  const char* what;   ///< what it configures and where it is given
  std::function<std::vector<ConfigFieldRow>()> rows;
  std::function<nlohmann::json()> defaults;
  std::function<void(const nlohmann::json&, const std::string&)> check;
};

template <typename T>
ConfigEntry Entry(const char* name, const char* what, T defaults = T{}) {
  return {name, what, [defaults] { return ConfigFieldRows(defaults); }, [defaults] { return ConfigToJson(defaults); },
          [defaults](const nlohmann::json& j, const std::string& source) { ConfigFromJson(j, source, defaults); }};
}

// The generator's files: "object_set" brings that set's defaults (sim::GeneratorConfigOverSet).
ConfigEntry GeneratorEntry() {
  ConfigEntry e = Entry<sim::GeneratorConfig>(
      "generator", "the random clutter generator (scene generate --config, run --generator-config; \"object_set\" "
                   "in a file brings that set's defaults)");
  e.check = [](const nlohmann::json& j, const std::string& source) { sim::GeneratorConfigOverSet(j, source); };
  return e;
}

const std::vector<ConfigEntry>& Entries() {
  static const std::vector<ConfigEntry> k = {
      Entry<control::ExecutorConfig>("executor",
                                     "an episode: planner, stop rules, and the segmentation, predicates, motion and "
                                     "relaxations below it (run --config / --executor-config, batch, the Python Env)"),
      Entry<perception::SegmentationConfig>("segmentation",
                                            "the tabletop pipeline (perceive --config, predicates --seg-config, "
                                            "bench perception --config; the executor's \"segmentation\")"),
      Entry<planning::PredicateConfig>("predicates",
                                       "the predicates and push costs, thesis defaults (predicates --config; the "
                                       "executor's \"predicates\" starts from its own defaults, see `config executor`)"),
      Entry<planning::ObjectGeometryConfig>("geometry", "grasp and push geometry (the predicates' \"geometry\")"),
      Entry<control::MotionConfig>("motion", "grasp and push motions (the executor's \"motion\")"),
      Entry<control::IkConfig>("ik", "inverse kinematics (the motion config's \"ik\")"),
      GeneratorEntry(),
      Entry<sim::KinectConfig>("kinect",
                               "the synthetic Kinect: intrinsics, renderer, noise model, rgb, labels (run and batch "
                               "--kinect-config, render --config, bench perception --kinect; the record's \"kinect\")"),
  };
  return k;
}

std::string HelpText() {
  std::string h =
      "usage: declutter config                  list the configs\n"
      "       declutter config NAME             its fields: key, unit, default, valid values, meaning\n"
      "       declutter config NAME --defaults  its defaults as JSON (every field; a starting file)\n"
      "       declutter config NAME --check FILE  read FILE as that config: ok, or the first bad field\n\n"
      "Every config file is JSON; a field left out keeps its default, an unknown key, a wrong type or a\n"
      "value outside its valid range is rejected with the file and the JSON path of the field (exit 2),\n"
      "e.g. run.json: $.segmentation.voxel_resolution_m: must be > 0 (got -0.1). A \"_comment\" key is\n"
      "allowed anywhere. Nested configs are objects (\"segmentation\": {...}); the units are the keys'\n"
      "suffixes (_m metres, _rad radians, _s seconds, _m_per_s, _rad_per_s, ...).\n\nconfigs:\n";
  for (const ConfigEntry& e : Entries()) h += "  " + std::string(e.name) + std::string(14 - std::string(e.name).size(), ' ') + e.what + "\n";
  h += "\nexamples:\n  declutter config executor\n  declutter config executor --defaults > run.json\n"
       "  declutter config executor --check run.json\n";
  return h;
}

int RunConfig(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"defaults", false}, {"check"}}, "config");
  if (args.positional().empty()) {
    if (args.Has("defaults") || args.Has("check")) throw BadInput("declutter config: name the config (see 'declutter config')");
    std::printf("%s", HelpText().c_str());
    return static_cast<int>(ExitCode::kOk);
  }
  args.RequirePositional(1, "the config's name");
  const std::string name = args.positional()[0];
  const ConfigEntry* entry = nullptr;
  std::string names;
  for (const ConfigEntry& e : Entries()) {
    if (name == e.name) entry = &e;
    names += (names.empty() ? "" : ", ") + std::string(e.name);
  }
  if (!entry) throw BadInput("declutter config: unknown config '" + name + "' (one of " + names + ")");
  if (args.Has("defaults") && args.Has("check")) throw BadInput("declutter config: give --defaults or --check, not both");
  if (args.Has("defaults")) {
    std::printf("%s\n", entry->defaults().dump(2).c_str());
  } else if (args.Has("check")) {
    const std::string path = args.Str("check", "");
    entry->check(LoadJsonFile(path), path);
    std::printf("%s: ok (a valid %s config)\n", path.c_str(), entry->name);
  } else {
    std::printf("%s config: %s\n\n%s", entry->name, entry->what, ConfigHelpText(entry->rows()).c_str());
  }
  return static_cast<int>(ExitCode::kOk);
}

const bool kRegistered = RegisterCommand({"config", "list every config's fields, write the defaults, check a file", HelpText(), &RunConfig});

}  // namespace
}  // namespace declutter::tools
