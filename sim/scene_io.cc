#include "sim/scene_io.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "common/error.h"
#include "common/json_reader.h"
#include "sim/scene_geometry.h"
#include "sim/world.h"

namespace declutter::sim {
namespace {

std::string ObjectWhere(const std::string& source, std::size_t index, ObjectId id) {
  return source + ": $.objects[" + std::to_string(index) + "] (id " + std::to_string(id.value()) + ")";
}

std::string Mm(double m) {
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << m * 1000.0 << " mm";
  return s.str();
}

SceneObject ReadObject(const JsonReader& r, std::map<int, std::string>* ids) {
  SceneObject o;
  int id = -1;
  r.Required("id", &id);
  if (id < 0) r.Fail("id", "must be >= 0 (got " + std::to_string(id) + ")");
  const auto dup = ids->find(id);
  if (dup != ids->end()) r.Fail("id", "duplicate id " + std::to_string(id) + " (also at " + dup->second + ")");
  (*ids)[id] = r.Where();
  o.id = ObjectId(id);
  std::string shape;
  r.Required("shape", &shape);
  if (shape == "box") {
    o.shape = ShapeType::kBox;
    r.Required("size_m", &o.size_m);
    for (int i = 0; i < 3; ++i) r.RequirePositive("size_m[" + std::to_string(i) + "]", o.size_m[i]);
    for (const char* k : {"radius_m", "height_m"}) {
      if (r.Has(k)) r.Fail(k, "not a field of a box (boxes have size_m)");
    }
  } else if (shape == "cylinder") {
    o.shape = ShapeType::kCylinder;
    r.Required("radius_m", &o.radius_m);
    r.Required("height_m", &o.height_m);
    r.RequirePositive("radius_m", o.radius_m);
    r.RequirePositive("height_m", o.height_m);
    if (r.Has("size_m")) r.Fail("size_m", "not a field of a cylinder (cylinders have radius_m and height_m)");
  } else {
    r.Fail("shape", "must be \"box\" or \"cylinder\" (got \"" + shape + "\")");
  }
  r.Required("position_m", &o.position_m);
  Eigen::Vector4d q(1, 0, 0, 0);
  r.Optional("orientation_wxyz", &q);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > 1e-3) {
    r.Fail("orientation_wxyz", "must be a unit quaternion (w, x, y, z); its norm is " + std::to_string(norm));
  }
  o.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  r.Optional("mass_kg", &o.mass_kg);
  r.RequirePositive("mass_kg", o.mass_kg);
  r.Optional("friction", &o.friction);
  r.RequirePositive("friction", o.friction);
  r.Optional("rgba", &o.rgba);
  for (int i = 0; i < 4; ++i) r.RequireRange("rgba[" + std::to_string(i) + "]", o.rgba[i], 0.0, 1.0);
  if (r.Has("removable")) {
    // Written by SceneToText for the reader's information; it must agree with the geometry.
    bool removable = false;
    r.Required("removable", &removable);
    const GripperDimensions gripper = DefaultGripperDimensions();
    if (removable != IsRemovable(o, gripper)) {
      std::ostringstream m;
      m.precision(4);
      m << "is " << (removable ? "true" : "false") << ", but the object's narrow horizontal side is "
        << NarrowHorizontalSideM(o) << " m against the gripper's opening " << gripper.opening_width_m << " m - fit clearance "
        << gripper.grasp_fit_clearance_m << " m (it is derived from the geometry: remove the field or fix the size)";
      r.Fail("removable", m.str());
    }
  }
  r.RejectUnknownKeys();
  return o;
}

/// `x` rounded to `decimals` decimal places, as the double nearest that decimal (so it prints short).
double Round(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  const double r = std::strtod(buf, nullptr);
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

nlohmann::ordered_json Array(std::initializer_list<double> v, int decimals) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (double x : v) a.push_back(Round(x, decimals));
  return a;
}

}  // namespace

Scene SceneFromJson(const nlohmann::json& json, const std::string& source, const WorldSpec& base,
                    const SceneValidation& validation) {
  JsonReader r(json, source);
  Scene s;
  s.world = base;
  r.Has("_comment");
  r.Optional("name", &s.name);
  std::map<int, std::string> ids;
  for (const JsonReader& e : r.Elements("objects")) s.objects.push_back(ReadObject(e, &ids));
  if (r.Has("table")) {
    const JsonReader t = r.Child("table");
    t.Optional("center_m", &s.world.table.center_m);
    t.Optional("top_z_m", &s.world.table.top_z_m);
    t.RejectUnknownKeys();
  }
  if (r.Has("bin")) {
    const JsonReader b = r.Child("bin");
    b.Optional("center_m", &s.world.bin.center_m);
    b.Optional("floor_z_m", &s.world.bin.floor_z_m);
    b.RejectUnknownKeys();
    if (s.world.bin.floor_z_m <= s.world.floor_z_m) b.Fail("floor_z_m", "must be above the floor (z = " + std::to_string(s.world.floor_z_m) + ")");
  }
  if (r.Has("generator")) {
    s.generator = json.at("generator");
    if (!s.generator.is_object()) r.Fail("generator", "expected a JSON object");
  }
  r.RejectUnknownKeys();
  // The bin must not stand inside the table.
  {
    const TableSpec& t = s.world.table;
    const BinSpec& b = s.world.bin;
    const bool overlap_xy = std::abs(b.center_m.x() - t.center_m.x()) < 0.5 * (b.outer_size_m.x() + t.size_m.x()) &&
                            std::abs(b.center_m.y() - t.center_m.y()) < 0.5 * (b.outer_size_m.y() + t.size_m.y());
    const bool overlap_z = b.floor_z_m - b.wall_thickness_m < t.top_z_m && b.floor_z_m + b.wall_height_m > t.top_z_m - t.thickness_m;
    if (overlap_xy && overlap_z) throw BadInput(source + ": $.bin: the bin overlaps the table");
  }
  if (validation.check_geometry) ValidateSceneGeometry(s, source, validation);
  return s;
}

void ValidateSceneGeometry(const Scene& scene, const std::string& source, const SceneValidation& validation) {
  const TableSpec& t = scene.world.table;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    if (!t.Contains(o.position_m.x(), o.position_m.y())) {
      std::ostringstream m;
      m << ObjectWhere(source, i, o.id) << ".position_m: (" << o.position_m.x() << ", " << o.position_m.y()
        << ") is not over the table top (x in [" << t.center_m.x() - 0.5 * t.size_m.x() << ", "
        << t.center_m.x() + 0.5 * t.size_m.x() << "], y in [" << t.center_m.y() - 0.5 * t.size_m.y() << ", "
        << t.center_m.y() + 0.5 * t.size_m.y() << "])";
      throw BadInput(m.str());
    }
    const double low = LowestPointZ(o);
    if (low < t.top_z_m - validation.penetration_tolerance_m) {
      throw BadInput(ObjectWhere(source, i, o.id) + ".position_m: the object reaches " + Mm(t.top_z_m - low) +
                     " below the table top");
    }
  }
  if (scene.objects.empty()) return;
  const SimWorld world(scene);
  const std::vector<ObjectContact> bad = FindInterpenetrations(world, validation.penetration_tolerance_m);
  if (!bad.empty()) {
    const ObjectContact& c = bad.front();
    std::string other = c.other;
    if (c.index_b >= 0) other = "$.objects[" + std::to_string(c.index_b) + "] (id " + std::to_string(scene.objects[c.index_b].id.value()) + ")";
    throw BadInput(ObjectWhere(source, c.index_a, scene.objects[c.index_a].id) + ": interpenetrates " + other + " by " +
                   Mm(-c.distance_m) + " (tolerance " + Mm(validation.penetration_tolerance_m) + ")");
  }
}

Scene LoadScene(const std::string& path, const SceneValidation& validation) {
  return LoadScene(path, DefaultWorldSpec(), validation);
}

Scene LoadScene(const std::string& path, const WorldSpec& base, const SceneValidation& validation) {
  return SceneFromJson(LoadJsonFile(path), path, base, validation);
}

std::string SceneToText(const Scene& scene, const WorldSpec& base) {
  const int kPos = 6, kQuat = 7, kNum = 9;  // decimals
  const GripperDimensions gripper = DefaultGripperDimensions();
  std::ostringstream out;
  out << "{\n  \"name\": " << nlohmann::json(scene.name).dump() << ",\n  \"objects\": [";
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    nlohmann::ordered_json j;
    j["id"] = o.id.value();
    if (o.shape == ShapeType::kBox) {
      j["shape"] = "box";
      j["size_m"] = Array({o.size_m.x(), o.size_m.y(), o.size_m.z()}, kNum);
    } else {
      j["shape"] = "cylinder";
      j["radius_m"] = Round(o.radius_m, kNum);
      j["height_m"] = Round(o.height_m, kNum);
    }
    j["position_m"] = Array({o.position_m.x(), o.position_m.y(), o.position_m.z()}, kPos);
    Eigen::Quaterniond q = o.orientation.normalized();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    j["orientation_wxyz"] = Array({q.w(), q.x(), q.y(), q.z()}, kQuat);
    j["mass_kg"] = Round(o.mass_kg, kNum);
    j["friction"] = Round(o.friction, kNum);
    j["rgba"] = Array({o.rgba[0], o.rgba[1], o.rgba[2], o.rgba[3]}, 4);
    // Decided on the object as written (sizes and orientation at their printed decimals), so that
    // reading the file back derives the same value even for an object at the boundary.
    SceneObject as_written = o;
    for (int k = 0; k < 3; ++k) as_written.size_m[k] = Round(o.size_m[k], kNum);
    as_written.radius_m = Round(o.radius_m, kNum);
    as_written.height_m = Round(o.height_m, kNum);
    as_written.orientation = Eigen::Quaterniond(Round(q.w(), kQuat), Round(q.x(), kQuat), Round(q.y(), kQuat), Round(q.z(), kQuat));
    j["removable"] = IsRemovable(as_written, gripper);
    out << (i == 0 ? "\n" : ",\n") << "    " << j.dump();
  }
  out << (scene.objects.empty() ? "]" : "\n  ]");
  const TableSpec& t = scene.world.table;
  if (t.center_m != base.table.center_m || t.top_z_m != base.table.top_z_m) {
    nlohmann::ordered_json j;
    j["center_m"] = Array({t.center_m.x(), t.center_m.y()}, kPos);
    j["top_z_m"] = Round(t.top_z_m, kPos);
    out << ",\n  \"table\": " << j.dump();
  }
  const BinSpec& b = scene.world.bin;
  if (b.center_m != base.bin.center_m || b.floor_z_m != base.bin.floor_z_m) {
    nlohmann::ordered_json j;
    j["center_m"] = Array({b.center_m.x(), b.center_m.y()}, kPos);
    j["floor_z_m"] = Round(b.floor_z_m, kPos);
    out << ",\n  \"bin\": " << j.dump();
  }
  if (!scene.generator.is_null()) out << ",\n  \"generator\": " << scene.generator.dump();
  out << "\n}\n";
  return out.str();
}

std::string SceneToText(const Scene& scene) { return SceneToText(scene, DefaultWorldSpec()); }

void SaveScene(const Scene& scene, const std::string& path) { WriteTextFile(path, SceneToText(scene)); }

}  // namespace declutter::sim
