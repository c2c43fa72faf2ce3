#pragma once
/// @file
/// Pictures of a symbolic state: the top view of the geometry behind the facts, drawn with cairo
/// (common/canvas.h) into a fixed rectangle, so the same code makes a PNG tile and an SVG.

#include <set>
#include <string>
#include <vector>

#include "common/canvas.h"
#include "common/png_io.h"
#include "perception/tabletop_scene.h"
#include "planning/gripper_model.h"
#include "planning/symbolic_state.h"

namespace declutter::planning {

/// What the top view marks beyond the state itself.
struct TopViewOptions {
  std::string highlight_action;  ///< the chosen action, e.g. "(push o2 dir3)", drawn thick in magenta
  std::set<int> disturbed_ids;   ///< objects (tracked ids) a previous action disturbed: outlined in orange
  double font_px = 12.0;         ///< size of the ids (labels are smaller)
};

/// A blocked grasp or push and what blocks it, as the top view labels it.
struct BlockedAction {
  std::string object;              ///< "o3"
  std::string action;              ///< "grasp" or "dir1".."dir4"
  std::vector<std::string> blockers;  ///< object names; "table" for a push off the table
};

/// The blocked actions of `state` from its block_grasp and block_dir facts, in object order.
std::vector<BlockedAction> BlockedActions(const SymbolicState& state);

/// Where the top view put the table: canvas position of a point in the table's 2-D frame
/// (TableFrame::To2d).
struct TopViewMap {
  Eigen::Vector2d centre_xy = Eigen::Vector2d::Zero();  ///< table 2-D point drawn at `mid`
  Eigen::Vector2d mid = Eigen::Vector2d::Zero();        ///< canvas point [px]
  double px_per_m = 1;                                  ///< scale
  Eigen::Vector2d ToCanvas(const Eigen::Vector2d& xy) const {
    return {mid.x() - (xy.y() - centre_xy.y()) * px_per_m, mid.y() - (xy.x() - centre_xy.x()) * px_per_m};
  }
};

/// Draws the top view (x of the robot base up, y to the left) into the rectangle (x, y, w, h) of
/// `canvas`, scaled to fit the objects and their pushes (at most 1.5 mm per pixel finer than the table
/// would need): the table hull, each object's footprint in its id colour (common IdColor) with its
/// name, its grasp (the open fingers' outline: green, red when blocked), its four push arrows from the
/// pusher's start (blue, red and numbered when blocked), a 10 cm scale bar and the chosen action.
/// Returns where it drew the table.
TopViewMap DrawStateTopView(const perception::TabletopScene& scene, const SymbolicState& state,
                            const GripperModel& gripper, Canvas* canvas, double x, double y, double w, double h,
                            const TopViewOptions& options = {});

/// The top view alone as a `width` x `height` image.
RgbImage DrawStateTopView(const perception::TabletopScene& scene, const SymbolicState& state,
                          const GripperModel& gripper, int width, int height, const TopViewOptions& options = {});

}  // namespace declutter::planning
