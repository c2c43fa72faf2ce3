#pragma once
/// @file
/// Pictures of a symbolic state: the top view of the geometry behind the facts.

#include <string>

#include "common/png_io.h"
#include "perception/tabletop_scene.h"
#include "planning/gripper_model.h"
#include "planning/symbolic_state.h"

namespace declutter::planning {

/// Top view (x of the robot base up, y to the left) at `pixel_m` metres per pixel: the table hull,
/// each object's footprint with its name, its grasp (the open gripper's outline: green, red when
/// blocked), its four push arrows from the pusher's start labelled with the push length in cm (red
/// when blocked, with the blockers; 'T' = off the table). `highlight_action` (e.g. "(push o2 dir3)")
/// is drawn thick in magenta.
RgbImage DrawStateTopView(const perception::TabletopScene& scene, const SymbolicState& state,
                          const GripperModel& gripper, double pixel_m, const std::string& highlight_action = "");

}  // namespace declutter::planning
