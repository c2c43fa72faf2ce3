#include "common/world_spec.h"

#include <cmath>

#include "common/json_reader.h"
#include "common/paths.h"

namespace declutter {

bool TableSpec::Contains(double x, double y, double margin_m) const {
  return std::abs(x - center_m.x()) <= 0.5 * size_m.x() - margin_m &&
         std::abs(y - center_m.y()) <= 0.5 * size_m.y() - margin_m;
}

bool BinSpec::Contains(const Eigen::Vector3d& p) const {
  return std::abs(p.x() - center_m.x()) <= 0.5 * outer_size_m.x() - wall_thickness_m &&
         std::abs(p.y() - center_m.y()) <= 0.5 * outer_size_m.y() - wall_thickness_m && p.z() >= floor_z_m - 0.02 &&
         p.z() <= floor_z_m + wall_height_m + heap_above_rim_m;
}

Eigen::Vector2d BinSpec::DropOffset(int k) const {
  const Eigen::Vector2d quarter = 0.25 * (outer_size_m - Eigen::Vector2d::Constant(2 * wall_thickness_m));
  static const int kSigns[4][2] = {{1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  const int i = ((k % 4) + 4) % 4;
  return {kSigns[i][0] * quarter.x(), kSigns[i][1] * quarter.y()};
}

WorldSpec LoadWorldSpec(const std::string& path) {
  const nlohmann::json j = LoadJsonFile(path);
  JsonReader r(j, path);
  WorldSpec w;
  r.Has("_comment");
  r.Required("floor_z_m", &w.floor_z_m);
  {
    JsonReader t = r.Child("table");
    t.Required("center_m", &w.table.center_m);
    t.Required("size_m", &w.table.size_m);
    t.Required("top_z_m", &w.table.top_z_m);
    t.Required("thickness_m", &w.table.thickness_m);
    t.Required("friction", &w.table.friction);
    t.RequirePositive("size_m[0]", w.table.size_m.x());
    t.RequirePositive("size_m[1]", w.table.size_m.y());
    t.RequirePositive("thickness_m", w.table.thickness_m);
    t.RequirePositive("friction", w.table.friction);
    t.RejectUnknownKeys();
  }
  {
    JsonReader b = r.Child("bin");
    b.Required("center_m", &w.bin.center_m);
    b.Required("floor_z_m", &w.bin.floor_z_m);
    b.Required("outer_size_m", &w.bin.outer_size_m);
    b.Required("wall_height_m", &w.bin.wall_height_m);
    b.Required("wall_thickness_m", &w.bin.wall_thickness_m);
    b.Required("drop_height_m", &w.bin.drop_height_m);
    b.RequirePositive("outer_size_m[0]", w.bin.outer_size_m.x());
    b.RequirePositive("outer_size_m[1]", w.bin.outer_size_m.y());
    b.RequirePositive("wall_height_m", w.bin.wall_height_m);
    b.RequirePositive("wall_thickness_m", w.bin.wall_thickness_m);
    b.RejectUnknownKeys();
  }
  {
    JsonReader c = r.Child("camera");
    c.Required("position_m", &w.camera.position_m);
    c.Required("look_at_m", &w.camera.look_at_m);
    c.Required("image_up_m", &w.camera.image_up_m);
    if ((w.camera.look_at_m - w.camera.position_m).norm() < 1e-6) c.Fail("look_at_m", "must differ from position_m");
    c.RejectUnknownKeys();
  }
  std::vector<double> home;
  r.Required("home_q_rad", &home);
  if (home.size() != 7) r.Fail("home_q_rad", "expected 7 joint angles, got " + std::to_string(home.size()));
  for (int i = 0; i < 7; ++i) w.home_q_rad[i] = home[i];
  r.RejectUnknownKeys();
  return w;
}

WorldSpec DefaultWorldSpec() { return LoadWorldSpec(DataPath("models/world.json")); }

}  // namespace declutter
