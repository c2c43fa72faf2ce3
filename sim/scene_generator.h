#pragma once
/// @file
/// Seeded random clutter, in two object sets:
/// - `default`, the generic mix: boxes whose narrow horizontal side is drawn continuously over
///   3-15 cm (a share `too_wide_fraction` of the objects above the gripper's opening, the rest below
///   it, so objects near the opening are common), the long side up to 15 cm, heights 3-15 cm;
///   cylinders of radius 1.5-5 cm, height 4-12 cm;
/// - `thesis`, the thesis' lab objects (ThesisCatalogue: 6 x 15 x 6 cm boxes, 8 cm cubes, ...) in its
///   kinds of clusters: touching rows, a box on a box, boxes standing on a side face.
/// Objects are placed as real clutter — most next to an earlier object with a small gap, some
/// resting on another — inside the band of top-down reach (0.3-0.8 m from the J1 axis, docs/facts/mujoco.md) unless asked
/// for unreachable ones; then settled by simulation in the full world (arm at home), with objects
/// that fell off, toppled, kept moving or ended unsupported re-placed, a bounded number of times.
/// Which objects are removable is not the generator's business: sim::IsRemovable decides it from
/// the settled geometry (and scene files record it).
/// All randomness comes from one Rng seeded with the seed: the same seed gives the same scene, bit
/// for bit (and SceneToText gives the same bytes).

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config_fields.h"
#include "common/world_spec.h"
#include "sim/scene.h"

namespace declutter::sim {

/// Which objects the generator draws.
enum class ObjectSet {
  kDefault,  ///< the generic mix (sizes drawn continuously)
  kThesis,   ///< the thesis' lab objects (ThesisCatalogue)
};
/// The sets' names in configs and on the command line.
inline const EnumNames<ObjectSet>& ConfigEnumNames(ObjectSet) {
  static const EnumNames<ObjectSet> k = {{ObjectSet::kDefault, "default"}, {ObjectSet::kThesis, "thesis"}};
  return k;
}
const char* ToString(ObjectSet set);
/// "default" | "thesis"; throws BadInput naming `where` otherwise.
ObjectSet ObjectSetFromString(const std::string& name, const std::string& where);

/// One object of the thesis' lab (its simulated test worlds' collision geometry).
struct CatalogueObject {
  const char* name;
  bool cylinder;
  double x_m, y_m, z_m;  ///< box sides; cylinder: x_m = radius, z_m = height
};
/// The thesis' lab objects: small cube 5 cm, large cube 8 cm, long box 6 x 15 x 7 and 6 x 15 x 6 cm,
/// flat boxes 5 x 8 x 4 and 6 x 8 x 4 cm, flat wide box 7 x 10 x 4 cm, small tall box 4 x 4 x 7 cm,
/// short cylinders of radius 3 and 2 cm (5 cm tall), the 1 L carton 6.4 x 9.5 x 19.5 cm.
const std::vector<CatalogueObject>& ThesisCatalogue();

/// The fields of GeneratorConfig (common/config_fields.h).
#define DECLUTTER_GENERATOR_CONFIG_FIELDS(FIELD)                                                                       \
  FIELD(ObjectSet, object_set, ObjectSet::kDefault, Any(),                                                             \
        "which objects are drawn (given in a file: that set's defaults apply)")                                        \
  FIELD(int, num_objects, 6, InRange(1, 20), "objects in the scene, 1..20")                                            \
  FIELD(int, num_unreachable, 0, NonNegative(), "of those, placed on the table beyond reach (0..num_objects)")         \
  FIELD(double, box_side_min_m, 0.03, Positive(),                                                                      \
        "default set: box sides (narrow side, long side, height) within [min, max]")                                   \
  FIELD(double, box_side_max_m, 0.15, Positive(), "default set: upper end of the box sides")                           \
  FIELD(double, cylinder_radius_min_m, 0.015, Positive(), "default set: cylinder radius range")                        \
  FIELD(double, cylinder_radius_max_m, 0.05, Positive(), "default set: upper end of the cylinder radius")              \
  FIELD(double, cylinder_height_min_m, 0.04, Positive(), "default set: cylinder height range")                         \
  FIELD(double, cylinder_height_max_m, 0.12, Positive(), "default set: upper end of the cylinder height")              \
  FIELD(double, cylinder_fraction, 0.3, InRange(0, 1), "default set: probability that an object is a cylinder")        \
  /* Default set: share of the table-standing objects whose narrow side is drawn above the gripper's                   \
     opening (up to box_side_max_m; at least 1 if N >= 3 and > 0); the others' narrow side is drawn                    \
     from [box_side_min_m, opening]. Both ranges meet at the opening: no size is left out. */                          \
  FIELD(double, too_wide_fraction, 0.2, InRange(0, 1),                                                                 \
        "default set: share of the objects whose narrow side is above the gripper's opening")                          \
  FIELD(double, stacked_fraction, 0.2, InRange(0, 1),                                                                  \
        "share of objects placed on another (at least 1 if N >= 3 and > 0)")                                           \
  FIELD(double, adjacent_probability, 0.8, InRange(0, 1),                                                              \
        "probability that a table-standing object is placed next to an earlier one")                                   \
  FIELD(double, adjacent_gap_max_m, 0.03, NonNegative(), "gap to that neighbour drawn from [0, max] ...")              \
  FIELD(double, touching_probability, 0.0, InRange(0, 1), "... or 0 (touching, as in a row) with this probability")    \
  FIELD(double, side_face_probability, 0.0, InRange(0, 1),                                                             \
        "thesis set: a box stands on one of its other faces (e.g. a 6 x 8 x 4 box on its 6 x 4 face)")                 \
  FIELD(double, reach_min_m, 0.30, Positive(), "reachable band: horizontal distance of the centre from the J1 axis")   \
  FIELD(double, reach_max_m, 0.80, Positive(), "reachable band: upper end")                                            \
  FIELD(double, unreachable_min_m, 0.90, Positive(), "unreachable objects: at least this far from the J1 axis")        \
  FIELD(double, table_margin_m, 0.01, NonNegative(), "footprints stay this far inside the table edge")                 \
  FIELD(double, density_min_kg_m3, 150.0, Positive(), "mass = density x volume, clamped to [mass_min, mass_max]")      \
  FIELD(double, density_max_kg_m3, 500.0, Positive(), "upper end of the density")                                      \
  FIELD(double, mass_min_kg, 0.05, Positive(), "lowest mass")                                                          \
  FIELD(double, mass_max_kg, 0.5, Positive(), "highest mass")                                                          \
  FIELD(double, friction_min, 0.5, Positive(), "sliding friction drawn from [min, max]")                               \
  FIELD(double, friction_max, 1.0, Positive(), "upper end of the sliding friction")                                    \
  FIELD(double, settle_time_s, 3.0, Positive(), "simulated time bound of one settling round")                          \
  FIELD(double, settle_speed_mps, 0.005, Positive(),                                                                   \
        "settled when every object is slower than this (SimWorld::ObjectSpeed)")                                       \
  FIELD(double, max_tilt_rad, 0.2, Positive(),                                                                         \
        "an object tilted more than this from upright after settling is re-placed")                                    \
  FIELD(int, max_rounds, 8, AtLeast(1), "settling rounds (re-placing the bad objects between them)")                   \
  FIELD(int, max_placement_tries, 200, AtLeast(1), "random tries to place one object")

/// Parameters of the clutter generator (`scene generate --config`, `run --generator-config`).
struct GeneratorConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_GENERATOR_CONFIG_FIELDS)
  /// num_unreachable <= num_objects; each range's max >= its min; unreachable_min_m > reach_max_m.
  static void CheckRelations(const GeneratorConfig& c, const ConfigPath& where);
};

/// `json` read over `base` (ReadConfig), where "object_set" is given over that set's
/// GeneratorDefaults instead (num_objects kept from `base`).
GeneratorConfig GeneratorConfigOverSet(const nlohmann::json& json, const std::string& source, const GeneratorConfig& base = {});

/// The generator's defaults for an object set: `default` as GeneratorConfig{}; `thesis` with the
/// thesis' kinds of clusters (every object but the first next to another with a gap of 0-3 cm,
/// touching in a quarter of the cases, a box on a box, a quarter of the boxes on a side face).
GeneratorConfig GeneratorDefaults(ObjectSet set);

/// Outcome of a generation.
struct GeneratorResult {
  Scene scene;              ///< settled poses; scene.generator records the seed and the counts
  bool complete = false;    ///< every object placed and settled within the bounds
  int rounds = 0;           ///< settling rounds used
  int replaced = 0;         ///< objects re-placed after a round
  std::string message;      ///< why it is incomplete ("" when complete)
};

/// Generates a settled clutter scene in `world`. Throws BadInput for a bad config; an incomplete
/// result (an object that could not be placed or settled within the bounds) is a status, not an
/// exception.
GeneratorResult GenerateScene(const GeneratorConfig& config, std::uint64_t seed, const WorldSpec& world);

}  // namespace declutter::sim
