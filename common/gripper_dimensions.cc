#include "common/gripper_dimensions.h"

#include "common/json_reader.h"
#include "common/paths.h"

namespace declutter {

GripperDimensions LoadGripperDimensions(const std::string& path) {
  const nlohmann::json j = LoadJsonFile(path);
  JsonReader r(j, path);
  GripperDimensions g;
  r.Has("_comment");
  r.Has("_wrist");
  r.Has("_grasp_fit");
  const std::pair<const char*, double*> fields[] = {
      {"opening_width_m", &g.opening_width_m},       {"closed_width_m", &g.closed_width_m},
      {"finger_thickness_m", &g.finger_thickness_m}, {"finger_depth_m", &g.finger_depth_m},
      {"finger_length_m", &g.finger_length_m},       {"tcp_from_mount_m", &g.tcp_from_mount_m},
      {"palm_mass_kg", &g.palm_mass_kg},             {"finger_mass_kg", &g.finger_mass_kg},
      {"finger_friction", &g.finger_friction},       {"finger_torsional_friction_m", &g.finger_torsional_friction_m},
      {"finger_kp_n_per_m", &g.finger_kp_n_per_m},
      {"finger_force_limit_n", &g.finger_force_limit_n},   {"wrist_envelope_width_m", &g.wrist_envelope_width_m},
      {"wrist_envelope_height_m", &g.wrist_envelope_height_m},
      {"grasp_fit_clearance_m", &g.grasp_fit_clearance_m}};
  for (const auto& [key, value] : fields) {
    r.Required(key, value);
    r.RequirePositive(key, *value);
  }
  r.RejectUnknownKeys();
  if (!(g.closed_width_m < g.opening_width_m)) r.Fail("closed_width_m", "must be smaller than opening_width_m");
  if (!(g.grasp_fit_clearance_m < g.opening_width_m)) r.Fail("grasp_fit_clearance_m", "must be smaller than opening_width_m");
  if (!(g.finger_length_m < g.tcp_from_mount_m)) r.Fail("finger_length_m", "must be smaller than tcp_from_mount_m");
  return g;
}

GripperDimensions DefaultGripperDimensions() { return LoadGripperDimensions(DataPath("models/gripper.json")); }

}  // namespace declutter
