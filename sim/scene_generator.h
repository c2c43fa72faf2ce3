#pragma once
/// @file
/// Seeded random clutter (issue 2): objects like the thesis' (boxes with sides 4-15 cm, cylinders of
/// radius 2-4 cm and height 4-12 cm) placed as real clutter — most next to an earlier object with a
/// 0-3 cm gap, some resting on another, some too wide for the gripper in both horizontal extents —
/// inside the band of top-down reach (0.3-0.8 m from the J1 axis, docs/facts/mujoco.md) unless asked
/// for unreachable ones; then settled by simulation in the full world (arm at home), with objects
/// that fell off, toppled, kept moving or ended unsupported re-placed, a bounded number of times.
/// All randomness comes from one Rng seeded with the seed: the same seed gives the same scene, bit
/// for bit (and SceneToText gives the same bytes).

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "common/world_spec.h"
#include "sim/scene.h"

namespace declutter::sim {

/// Parameters of the clutter generator.
struct GeneratorConfig {
  int num_objects = 6;                 ///< objects in the scene, 1..20
  int num_unreachable = 0;             ///< of those, placed on the table beyond reach (0..num_objects)
  double box_side_min_m = 0.04;        ///< box side lengths are drawn from [min, max]
  double box_side_max_m = 0.15;
  double cylinder_radius_min_m = 0.02; ///< cylinder radius range
  double cylinder_radius_max_m = 0.04;
  double cylinder_height_min_m = 0.04; ///< cylinder height range
  double cylinder_height_max_m = 0.12;
  double cylinder_fraction = 0.3;      ///< probability that an object is a cylinder
  double too_wide_fraction = 0.2;      ///< share of objects wider than the gripper opening both ways (at least 1 if N >= 3 and > 0)
  double stacked_fraction = 0.2;       ///< share of objects placed on another (at least 1 if N >= 3 and > 0)
  double adjacent_probability = 0.8;   ///< probability that a table-standing object is placed next to an earlier one
  double adjacent_gap_max_m = 0.03;    ///< gap to that neighbour drawn from [0, max]
  double reach_min_m = 0.30;           ///< reachable band: horizontal distance of the centre from the J1 axis
  double reach_max_m = 0.80;
  double unreachable_min_m = 0.90;     ///< unreachable objects: at least this far from the J1 axis
  double table_margin_m = 0.01;        ///< footprints stay this far inside the table edge
  double density_min_kg_m3 = 150.0;    ///< mass = density x volume, clamped to [mass_min, mass_max]
  double density_max_kg_m3 = 500.0;
  double mass_min_kg = 0.05;
  double mass_max_kg = 0.5;
  double friction_min = 0.5;           ///< sliding friction drawn from [min, max]
  double friction_max = 1.0;
  double settle_time_s = 3.0;          ///< simulated time bound of one settling round
  double settle_speed_mps = 0.005;     ///< settled when every object is slower than this (SimWorld::ObjectSpeed)
  double max_tilt_rad = 0.2;           ///< an object tilted more than this from upright after settling is re-placed
  int max_rounds = 8;                  ///< settling rounds (re-placing the bad objects between them)
  int max_placement_tries = 200;       ///< random tries to place one object

  /// Reads the fields present in `json` (unknown keys rejected); validates.
  static GeneratorConfig FromJson(const nlohmann::json& json, const std::string& source);
  /// Throws BadInput naming the first bad field.
  void Validate() const;
};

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
