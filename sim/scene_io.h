#pragma once
/// @file
/// Reading, validating and writing scene files (format: sim/scene.h, README "Scene files").
///
/// Loading validates everything and throws BadInput naming the file and the JSON path:
/// unknown keys, wrong types, missing fields, non-positive sizes/masses/friction, rgba outside
/// [0, 1], non-unit quaternions, duplicate ids, objects whose centre is not over the table top or
/// whose lowest point is below it, and objects that interpenetrate each other, the table, the bin or
/// the robot at home by more than 1 mm (MuJoCo's collision detection on the compiled world).
/// Writing is deterministic: the same scene gives byte-identical text.

#include <nlohmann/json.hpp>

#include <string>

#include "common/world_spec.h"
#include "sim/scene.h"

namespace declutter::sim {

/// Options of scene validation.
struct SceneValidation {
  double penetration_tolerance_m = 0.001;  ///< allowed interpenetration at load
  bool check_geometry = true;              ///< false: fields only (no world is compiled)
};

/// Parses and validates a scene document. `source` names it in errors (usually the file name);
/// `base` is the world before the scene's table/bin overrides. Throws BadInput.
Scene SceneFromJson(const nlohmann::json& json, const std::string& source, const WorldSpec& base,
                    const SceneValidation& validation = {});
/// Loads and validates a scene file against models/world.json. Throws BadInput.
Scene LoadScene(const std::string& path, const SceneValidation& validation = {});
/// Same, against an explicit base world.
Scene LoadScene(const std::string& path, const WorldSpec& base, const SceneValidation& validation = {});

/// Geometric validation alone (what SceneFromJson does after reading the fields): throws BadInput
/// naming `source: $.objects[i]` (and the id) for objects off the table top, below it, or
/// interpenetrating anything by more than the tolerance.
void ValidateSceneGeometry(const Scene& scene, const std::string& source, const SceneValidation& validation = {});

/// The scene as JSON text: positions rounded to 1e-6 m, quaternions to 1e-7 (w >= 0), table/bin
/// overrides written where scene.world differs from `base`. Deterministic.
std::string SceneToText(const Scene& scene, const WorldSpec& base);
/// SceneToText against models/world.json.
std::string SceneToText(const Scene& scene);
/// Writes SceneToText(scene) to `path` (atomically).
void SaveScene(const Scene& scene, const std::string& path);

}  // namespace declutter::sim
