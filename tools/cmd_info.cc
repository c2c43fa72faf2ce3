// `declutter info`: what this build is and which models it reads.

#include <cstdio>

#include "common/gripper_dimensions.h"
#include "common/paths.h"
#include "common/world_spec.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter info\n\n"
    "Prints the build revision, the data root and a summary of the models (gripper, table, bin,\n"
    "camera mount, home pose). Fails with exit code 2 if a model file is malformed.\n";

int RunInfo(const std::vector<std::string>& tokens) {
  Args args(tokens, {}, "info");
  args.RequirePositional(0, "no arguments");
  const GripperDimensions g = DefaultGripperDimensions();
  const WorldSpec w = DefaultWorldSpec();
  std::printf("declutter %s\ndata root: %s\n", BuildRevision().c_str(), DataRoot().c_str());
  std::printf("gripper: opening %.3f m, closed %.3f m, fingers %.3f x %.3f x %.3f m, TCP %.3f m below the tool plate\n",
              g.opening_width_m, g.closed_width_m, g.finger_thickness_m, g.finger_depth_m, g.finger_length_m,
              g.tcp_from_mount_m);
  std::printf("table: %.2f x %.2f m, centre (%.2f, %.2f), top at z = %.3f m (robot base frame)\n", w.table.size_m.x(),
              w.table.size_m.y(), w.table.center_m.x(), w.table.center_m.y(), w.table.top_z_m);
  std::printf("bin: %.2f x %.2f m at (%.2f, %.2f), floor z = %.2f m\n", w.bin.outer_size_m.x(), w.bin.outer_size_m.y(),
              w.bin.center_m.x(), w.bin.center_m.y(), w.bin.floor_z_m);
  std::printf("camera: at (%.2f, %.2f, %.2f) looking at (%.2f, %.2f, %.2f)\n", w.camera.position_m.x(),
              w.camera.position_m.y(), w.camera.position_m.z(), w.camera.look_at_m.x(), w.camera.look_at_m.y(),
              w.camera.look_at_m.z());
  return 0;
}

const bool kRegistered = RegisterCommand({"info", "print the build and model summary", kHelp, &RunInfo});

}  // namespace
}  // namespace declutter::tools
