#include "sim/scene_generator.h"

#include "common/gripper_dimensions.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <vector>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/rng.h"
#include "sim/scene_geometry.h"
#include "sim/scene_io.h"
#include "sim/world.h"

namespace declutter::sim {
namespace {

/// How an object is meant to be placed.
enum class Role { kFree, kAdjacent, kStacked };

struct Slot {
  Role role = Role::kFree;
  bool too_wide = false;
  bool unreachable = false;
};

constexpr double kUnbounded = std::numeric_limits<double>::infinity();
// A box carries another only if its narrow side is at least this wide.
constexpr double kMinSupportSideM = 0.04;

const Eigen::Vector4d kPalette[] = {
    {0.85, 0.20, 0.20, 1}, {0.20, 0.60, 0.90, 1}, {0.30, 0.70, 0.30, 1}, {0.90, 0.80, 0.20, 1},
    {0.60, 0.30, 0.80, 1}, {0.95, 0.55, 0.15, 1}, {0.15, 0.75, 0.70, 1}, {0.90, 0.45, 0.65, 1},
    {0.55, 0.40, 0.25, 1}, {0.95, 0.95, 0.90, 1},
};

double Yaw(const SceneObject& o) {
  const Eigen::Matrix3d R = o.orientation.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

Eigen::Quaterniond YawQuat(double yaw) { return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())); }

/// Half extents of the object in its own frame (cylinder: its bounding square).
Eigen::Vector3d LocalHalf(const SceneObject& o) {
  return o.shape == ShapeType::kBox ? Eigen::Vector3d(0.5 * o.size_m) : Eigen::Vector3d(o.radius_m, o.radius_m, 0.5 * o.height_m);
}

class Generator {
 public:
  Generator(const GeneratorConfig& c, std::uint64_t seed, const WorldSpec& w)
      : c_(c), rng_(seed), world_(w), opening_m_(DefaultGripperDimensions().opening_width_m) {}

  GeneratorResult Run(std::uint64_t seed) {
    AssignSlots();
    std::vector<SceneObject> objects;  // kept sorted by id; object id k uses slots_[k]
    GeneratorResult result;
    std::vector<int> pending(c_.num_objects);
    std::iota(pending.begin(), pending.end(), 0);
    for (result.rounds = 1; result.rounds <= c_.max_rounds; ++result.rounds) {
      // Place what is pending (in slot order, so supports come before what they carry).
      std::sort(pending.begin(), pending.end());
      for (int s : pending) {
        SceneObject o;
        if (!Place(s, objects, &o)) {
          result.message = "could not place object " + std::to_string(s) + " in " + std::to_string(c_.max_placement_tries) +
                           " tries (the table is too full)";
          return Finish(std::move(result), objects, seed);
        }
        objects.push_back(o);
      }
      std::sort(objects.begin(), objects.end(), [](const SceneObject& a, const SceneObject& b) { return a.id < b.id; });
      pending.clear();
      // Settle everything and look for bad objects.
      Scene scene = MakeScene(objects, seed);
      SimWorld sim(scene);
      const SettleResult settle = sim.Settle(c_.settle_time_s, c_.settle_speed_mps);
      const Scene settled = sim.CurrentScene();
      std::vector<std::string> problem(objects.size());
      if (settle.status != SimStatus::kOk) {
        std::fill(problem.begin(), problem.end(), "unstable simulation: " + sim.status_message());
      } else {
        const std::vector<Support> supports = FindSupports(sim);
        for (std::size_t k = 0; k < objects.size(); ++k) {
          problem[k] = Problem(settled.objects[k], slots_[objects[k].id.value()], supports[k], sim.ObjectSpeed(k));
        }
        for (const ObjectContact& p : FindInterpenetrations(sim, 0.0008)) {
          if (problem[p.index_a].empty()) problem[p.index_a] = "interpenetrates " + p.other;
        }
      }
      std::string problems;
      for (std::size_t k = 0; k < objects.size(); ++k) {
        if (!problem[k].empty()) problems += (problems.empty() ? "" : "; ") + ("object " + std::to_string(objects[k].id.value()) + " " + problem[k]);
      }
      const std::vector<bool> bad = [&] {
        std::vector<bool> b(objects.size());
        for (std::size_t k = 0; k < objects.size(); ++k) b[k] = !problem[k].empty();
        return b;
      }();
      last_problems_ = problems;
      // Keep the good ones at their settled poses; re-place the bad ones next round.
      std::vector<SceneObject> kept;
      for (std::size_t k = 0; k < objects.size(); ++k) {
        if (bad[k]) {
          pending.push_back(objects[k].id.value());
        } else {
          kept.push_back(settled.objects[k]);
        }
      }
      if (pending.empty()) {
        objects = settled.objects;
        result.complete = true;
        return Finish(std::move(result), objects, seed);
      }
      result.replaced += static_cast<int>(pending.size());
      objects = kept;
    }
    result.rounds = c_.max_rounds;
    result.message = std::to_string(pending.size()) + " object(s) still bad after " + std::to_string(c_.max_rounds) +
                     " settling rounds: " + last_problems_;
    return Finish(std::move(result), objects, seed);
  }

 private:
  void AssignSlots() {
    const int n = c_.num_objects;
    slots_.assign(n, Slot{});
    placed_role_.assign(n, Role::kFree);
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    Shuffle(&order);
    int next = 0;
    for (int k = 0; k < c_.num_unreachable; ++k) slots_[order[next++]].unreachable = true;
    const int stacked = n >= 3 && c_.stacked_fraction > 0 ? std::max(1, static_cast<int>(std::lround(c_.stacked_fraction * n))) : 0;
    // The thesis set's objects come from its catalogue, too-wide ones (8 cm cubes) included.
    const int wide = c_.object_set == ObjectSet::kDefault && n >= 3 && c_.too_wide_fraction > 0
                         ? std::max(1, static_cast<int>(std::lround(c_.too_wide_fraction * n)))
                         : 0;
    // Stacked objects need an earlier object to stand on: never slot 0; reachable ones only.
    std::vector<int> candidates;
    for (int i = 1; i < n; ++i) {
      if (!slots_[i].unreachable) candidates.push_back(i);
    }
    Shuffle(&candidates);
    for (int k = 0; k < stacked && k < static_cast<int>(candidates.size()); ++k) slots_[candidates[k]].role = Role::kStacked;
    std::vector<int> ground;
    for (int i = 0; i < n; ++i) {
      if (slots_[i].role != Role::kStacked) ground.push_back(i);
    }
    Shuffle(&ground);
    for (int k = 0; k < wide && k < static_cast<int>(ground.size()); ++k) slots_[ground[k]].too_wide = true;
    for (int i = 1; i < n; ++i) {
      if (slots_[i].role == Role::kFree && rng_.Bernoulli(c_.adjacent_probability)) slots_[i].role = Role::kAdjacent;
    }
  }

  void Shuffle(std::vector<int>* v) {  // Fisher-Yates on our own Rng (std::shuffle is implementation-defined)
    for (int i = static_cast<int>(v->size()) - 1; i > 0; --i) std::swap((*v)[i], (*v)[rng_.UniformInt(0, i)]);
  }

  /// Draws shape, size, mass, friction and colour for a slot. `max_side_m` bounds the horizontal
  /// size (both sides; for a thesis object on a support: its narrow side) and `max_long_m` the
  /// longer horizontal side of a thesis object placed on a support.
  SceneObject Draw(int slot, double max_side_m, double max_long_m) {
    SceneObject o;
    o.id = ObjectId(slot);
    if (c_.object_set == ObjectSet::kThesis) {
      DrawThesis(max_side_m, max_long_m, &o);
    } else {
      DrawDefault(slots_[slot], max_side_m, &o);
    }
    // Millimetres, grams and hundredths: readable scene files.
    auto mm = [](double x) { return std::round(x * 1000.0) / 1000.0; };
    o.size_m = o.size_m.unaryExpr(mm);
    o.radius_m = mm(o.radius_m);
    o.height_m = mm(o.height_m);
    const double volume = o.shape == ShapeType::kBox ? o.size_m.prod() : M_PI * o.radius_m * o.radius_m * o.height_m;
    o.mass_kg = std::clamp(rng_.Uniform(c_.density_min_kg_m3, c_.density_max_kg_m3) * volume, c_.mass_min_kg, c_.mass_max_kg);
    o.mass_kg = mm(o.mass_kg);
    o.friction = std::round(100.0 * rng_.Uniform(c_.friction_min, c_.friction_max)) / 100.0;
    o.rgba = kPalette[rng_.UniformInt(0, static_cast<int>(std::size(kPalette)) - 1)];
    return o;
  }

  /// The generic mix: the narrow side drawn continuously on its side of the opening (the too-wide
  /// slots above it, the others below it), the long side from the narrow side up, the height freely.
  void DrawDefault(const Slot& s, double max_side_m, SceneObject* o) {
    const double hi = std::min(c_.box_side_max_m, max_side_m);
    if (rng_.Bernoulli(c_.cylinder_fraction)) {
      o->shape = ShapeType::kCylinder;
      const double r_hi = std::min(c_.cylinder_radius_max_m, 0.5 * max_side_m);
      const double split = std::clamp(0.5 * opening_m_, c_.cylinder_radius_min_m, r_hi);
      const double lo = s.too_wide ? split : c_.cylinder_radius_min_m, up = s.too_wide ? r_hi : split;
      o->radius_m = rng_.Uniform(lo, std::max(lo, up));
      o->height_m = rng_.Uniform(c_.cylinder_height_min_m, c_.cylinder_height_max_m);
      return;
    }
    o->shape = ShapeType::kBox;
    const double split = std::clamp(opening_m_, c_.box_side_min_m, hi);
    const double lo = s.too_wide ? split : c_.box_side_min_m, up = s.too_wide ? hi : split;
    const double narrow = rng_.Uniform(lo, std::max(lo, up));
    const double wide = rng_.Uniform(narrow, std::max(narrow, hi));
    const bool narrow_x = rng_.Bernoulli(0.5);
    o->size_m = Eigen::Vector3d(narrow_x ? narrow : wide, narrow_x ? wide : narrow,
                                rng_.Uniform(c_.box_side_min_m, c_.box_side_max_m));
  }

  /// A thesis lab object that fits within max_side_m x max_long_m horizontally (any, if none fits
  /// the bounds given: the placement then fails and is retried), a box possibly on a side face.
  void DrawThesis(double max_side_m, double max_long_m, SceneObject* o) {
    const std::vector<CatalogueObject>& all = ThesisCatalogue();
    struct Option { CatalogueObject c; Eigen::Vector3d sides; };
    std::vector<Option> options;
    for (const CatalogueObject& c : all) {
      std::vector<Eigen::Vector3d> poses = {Eigen::Vector3d(c.x_m, c.y_m, c.z_m)};
      if (c.cylinder) poses = {Eigen::Vector3d(2 * c.x_m, 2 * c.x_m, c.z_m)};
      for (const Eigen::Vector3d& p : poses) {
        const double narrow = std::min(p.x(), p.y()), wide = std::max(p.x(), p.y());
        if (narrow <= max_side_m + 1e-9 && wide <= max_long_m + 1e-9) options.push_back({c, p});
      }
    }
    if (options.empty()) {
      for (const CatalogueObject& c : all) options.push_back({c, Eigen::Vector3d(c.x_m, c.y_m, c.z_m)});
    }
    const Option& pick = options[rng_.UniformInt(0, static_cast<int>(options.size()) - 1)];
    if (pick.c.cylinder) {
      o->shape = ShapeType::kCylinder;
      o->radius_m = pick.c.x_m;
      o->height_m = pick.c.z_m;
      return;
    }
    o->shape = ShapeType::kBox;
    Eigen::Vector3d size(pick.c.x_m, pick.c.y_m, pick.c.z_m);
    // On a side face: another side vertical (a box is a box; its footprint and height change).
    // Only on the table (max_long_m is infinite there): on a support it keeps its flat face down.
    if (std::isinf(max_long_m) && rng_.Bernoulli(c_.side_face_probability)) {
      const int up = rng_.Bernoulli(0.5) ? 0 : 1;
      std::swap(size[up], size[2]);
    }
    if (rng_.Bernoulli(0.5)) std::swap(size[0], size[1]);
    o->size_m = size;
  }

  double Height(const SceneObject& o) const { return o.shape == ShapeType::kBox ? o.size_m.z() : o.height_m; }

  /// Footprint on the table and centre in the slot's band.
  bool Admissible(const SceneObject& o, const Slot& s) const {
    const TableSpec& t = world_.table;
    const Eigen::Vector3d h = AabbHalfExtents(o);
    if (std::abs(o.position_m.x() - t.center_m.x()) + h.x() > 0.5 * t.size_m.x() - c_.table_margin_m) return false;
    if (std::abs(o.position_m.y() - t.center_m.y()) + h.y() > 0.5 * t.size_m.y() - c_.table_margin_m) return false;
    const double r = o.position_m.head<2>().norm();
    return s.unreachable ? r >= c_.unreachable_min_m : (r >= c_.reach_min_m && r <= c_.reach_max_m);
  }

  bool Clear(const SceneObject& o, const std::vector<SceneObject>& others, int support) const {
    for (std::size_t k = 0; k < others.size(); ++k) {
      const double gap = BoundingBoxGap(o, others[k]);
      if (gap < (static_cast<int>(k) == support ? -1e-9 : 0.0)) return false;
    }
    return true;
  }

  /// Ground objects (standing on the table, upright) of the same reachability as slot s.
  std::vector<int> GroundObjects(const std::vector<SceneObject>& objects, bool unreachable) const {
    std::vector<int> out;
    for (std::size_t k = 0; k < objects.size(); ++k) {
      const SceneObject& o = objects[k];
      const bool on_table = LowestPointZ(o) < world_.table.top_z_m + 0.003;
      const bool far = o.position_m.head<2>().norm() >= c_.unreachable_min_m;
      if (on_table && far == unreachable) out.push_back(static_cast<int>(k));
    }
    return out;
  }

  bool Place(int slot, const std::vector<SceneObject>& objects, SceneObject* out) {
    const Slot& s = slots_[slot];
    const double top = world_.table.top_z_m;
    for (int attempt = 0; attempt < c_.max_placement_tries; ++attempt) {
      // The role's own placement for the first half of the tries, then free placement.
      const Role role = attempt < c_.max_placement_tries / 2 ? s.role : Role::kFree;
      const std::vector<int> ground = GroundObjects(objects, s.unreachable);
      if (role == Role::kStacked) {
        std::vector<int> supports;
        for (int k : ground) {
          const SceneObject& g = objects[k];
          // A box a little wider than the smallest object (graspable boxes, 4-4.5 cm across, too):
          // what it carries is drawn no wider than its narrow side; unstable stacks are re-placed.
          if (g.shape == ShapeType::kBox && std::min(g.size_m.x(), g.size_m.y()) >= kMinSupportSideM) supports.push_back(k);
        }
        if (supports.empty()) continue;
        const int k = supports[rng_.UniformInt(0, static_cast<int>(supports.size()) - 1)];
        const SceneObject& g = objects[k];
        const bool thesis = c_.object_set == ObjectSet::kThesis;
        const double g_narrow = std::min(g.size_m.x(), g.size_m.y()), g_long = std::max(g.size_m.x(), g.size_m.y());
        // The default set: no wider than the support's narrow side, any yaw near the support's. A thesis
        // object: within the support's top, its long side along the support's (a box on a box).
        SceneObject o = Draw(slot, g_narrow, thesis ? g_long : g_narrow);
        if (thesis && o.shape == ShapeType::kBox && (o.size_m.x() >= o.size_m.y()) != (g.size_m.x() >= g.size_m.y()))
          std::swap(o.size_m.x(), o.size_m.y());
        const double yaw = Yaw(g) + (thesis ? rng_.Uniform(-0.1, 0.1) : rng_.Uniform(-0.3, 0.3));
        o.orientation = YawQuat(yaw);
        const Eigen::Vector3d hg = LocalHalf(g), ho = LocalHalf(o);
        const Eigen::Vector3d offset_G(rng_.Uniform(-0.5, 0.5) * std::max(0.0, hg.x() - ho.x()),
                                       rng_.Uniform(-0.5, 0.5) * std::max(0.0, hg.y() - ho.y()), 0.0);
        o.position_m = g.position_m + g.orientation * offset_G;
        // 1 mm above the support's top: a settled support is tilted by a hair.
        o.position_m.z() = g.position_m.z() + 0.5 * Height(g) + 0.5 * Height(o) + 0.001;
        if (Admissible(o, s) && Clear(o, objects, k)) {
          *out = o;
          placed_role_[slot] = Role::kStacked;
          return true;
        }
      } else if (role == Role::kAdjacent && !ground.empty()) {
        const int k = ground[rng_.UniformInt(0, static_cast<int>(ground.size()) - 1)];
        const SceneObject& g = objects[k];
        SceneObject o = Draw(slot, c_.box_side_max_m, kUnbounded);
        o.orientation = g.orientation.normalized();  // same yaw (ground objects are upright)
        const int axis = static_cast<int>(rng_.UniformInt(0, 3));  // +x, -x, +y, -y of the neighbour
        const int i = axis / 2, j = 1 - i;
        const double sign = axis % 2 == 0 ? 1.0 : -1.0;
        const Eigen::Vector3d hg = LocalHalf(g), ho = LocalHalf(o);
        // Touching (a row): 0.2 mm apart, which MuJoCo's contacts close as the scene settles.
        const double gap = rng_.Bernoulli(c_.touching_probability) ? 0.0002 : rng_.Uniform(0.0, c_.adjacent_gap_max_m);
        Eigen::Vector3d offset_G = Eigen::Vector3d::Zero();
        offset_G[i] = sign * (hg[i] + gap + ho[i]);
        offset_G[j] = rng_.Uniform(-0.7, 0.7) * hg[j];
        o.position_m = g.position_m + g.orientation * offset_G;
        o.position_m.z() = top + 0.5 * Height(o);
        if (Admissible(o, s) && Clear(o, objects, -1)) {
          *out = o;
          placed_role_[slot] = Role::kAdjacent;
          return true;
        }
      } else {
        SceneObject o = Draw(slot, c_.box_side_max_m, kUnbounded);
        const double r = s.unreachable ? rng_.Uniform(c_.unreachable_min_m, c_.unreachable_min_m + 0.35)
                                       : rng_.Uniform(c_.reach_min_m + 0.03, c_.reach_max_m - 0.03);
        const double phi = rng_.Uniform(-0.5 * M_PI, 0.5 * M_PI);
        o.position_m = Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), top + 0.5 * Height(o));
        o.orientation = YawQuat(rng_.Uniform(-M_PI, M_PI));
        if (Admissible(o, s) && Clear(o, objects, -1)) {
          *out = o;
          placed_role_[slot] = Role::kFree;
          return true;
        }
      }
    }
    return false;
  }

  /// Why a settled object must be re-placed ("" if it is fine).
  std::string Problem(const SceneObject& o, const Slot& s, const Support& support, double speed) const {
    const TableSpec& t = world_.table;
    if (!t.Contains(o.position_m.x(), o.position_m.y()) || o.position_m.z() < t.top_z_m) return "fell off the table";
    const double up = std::abs(o.orientation.toRotationMatrix()(2, 2));
    if (up < std::cos(c_.max_tilt_rad)) return "toppled or leans (tilt " + std::to_string(std::acos(std::min(1.0, up))) + " rad)";
    if (speed >= c_.settle_speed_mps) return "still moves (" + std::to_string(speed) + " m/s)";
    if (!support.on_table && support.on_objects.empty()) return "rests on nothing";
    if (placed_role_[o.id.value()] == Role::kStacked && support.on_objects.empty()) return "slid off the object it was stacked on";
    const double r = o.position_m.head<2>().norm();
    if (s.unreachable ? r < c_.unreachable_min_m : (r < c_.reach_min_m || r > c_.reach_max_m)) {
      return "left its band (" + std::to_string(r) + " m from the J1 axis)";
    }
    return "";
  }

  Scene MakeScene(const std::vector<SceneObject>& objects, std::uint64_t seed) const {
    Scene scene;
    scene.name = "clutter_seed" + std::to_string(seed) + "_n" + std::to_string(c_.num_objects);
    scene.world = world_;
    scene.objects = objects;
    std::sort(scene.objects.begin(), scene.objects.end(),
              [](const SceneObject& a, const SceneObject& b) { return a.id < b.id; });
    return scene;
  }

  GeneratorResult Finish(GeneratorResult result, const std::vector<SceneObject>& objects, std::uint64_t seed) const {
    result.scene = MakeScene(objects, seed);
    result.scene.generator = {{"seed", seed},
                              {"object_set", ToString(c_.object_set)},
                              {"objects", c_.num_objects},
                              {"unreachable", c_.num_unreachable},
                              {"rounds", result.rounds},
                              {"replaced", result.replaced}};
    if (result.complete) {
      try {
        ValidateSceneGeometry(result.scene, "generated scene");
      } catch (const BadInput& e) {
        result.complete = false;
        result.message = e.what();
      }
    }
    return result;
  }

  GeneratorConfig c_;
  Rng rng_;
  WorldSpec world_;
  double opening_m_;  // the gripper's opening (models/gripper.json)
  std::vector<Slot> slots_;
  std::vector<Role> placed_role_;  // how each object was actually placed (a role may fall back to free)
  std::string last_problems_;
};

}  // namespace

const char* ToString(ObjectSet set) { return EnumName(set); }

ObjectSet ObjectSetFromString(const std::string& name, const std::string& where) {
  for (const auto& [set, set_name] : ConfigEnumNames(ObjectSet{}))
    if (name == set_name) return set;
  throw BadInput(where + ": object set must be \"default\" or \"thesis\" (got \"" + name + "\")");
}

const std::vector<CatalogueObject>& ThesisCatalogue() {
  static const std::vector<CatalogueObject> kCatalogue = {
      {"small cube", false, 0.05, 0.05, 0.05},      {"large cube", false, 0.08, 0.08, 0.08},
      {"long box, tall", false, 0.06, 0.15, 0.07},  {"long box", false, 0.06, 0.15, 0.06},
      {"flat box", false, 0.05, 0.08, 0.04},        {"flat box", false, 0.06, 0.08, 0.04},
      {"flat wide box", false, 0.07, 0.10, 0.04},   {"small tall box", false, 0.04, 0.04, 0.07},
      {"short cylinder", true, 0.03, 0.0, 0.05},    {"short cylinder", true, 0.02, 0.0, 0.05},
      {"1 L carton", false, 0.064, 0.095, 0.195},
  };
  return kCatalogue;
}

GeneratorConfig GeneratorDefaults(ObjectSet set) {
  GeneratorConfig c;
  if (set == ObjectSet::kThesis) {
    c.object_set = ObjectSet::kThesis;
    c.num_objects = 5;
    c.adjacent_probability = 1.0;
    c.adjacent_gap_max_m = 0.03;
    c.touching_probability = 0.25;
    c.side_face_probability = 0.25;
    c.stacked_fraction = 0.2;
  }
  return c;
}

GeneratorConfig GeneratorConfigOverSet(const nlohmann::json& json, const std::string& source, const GeneratorConfig& base) {
  const JsonReader r(json, source);
  GeneratorConfig c = base;
  if (r.Has("object_set")) {
    std::string set;
    r.Required("object_set", &set);
    c = GeneratorDefaults(ObjectSetFromString(set, r.Where("object_set")));  // the set's defaults, then the fields given
    c.num_objects = base.num_objects;
  }
  ReadConfig(r, &c);
  return c;
}

void GeneratorConfig::CheckRelations(const GeneratorConfig& c, const ConfigPath& where) {
  if (c.num_unreachable > c.num_objects) where.Fail("num_unreachable", "must be in [0, num_objects]");
  const auto range = [&](const char* lo_name, double lo, const char* hi_name, double hi) {
    if (!(hi >= lo)) where.Fail(hi_name, std::string("must be >= ") + lo_name);
  };
  range("box_side_min_m", c.box_side_min_m, "box_side_max_m", c.box_side_max_m);
  range("cylinder_radius_min_m", c.cylinder_radius_min_m, "cylinder_radius_max_m", c.cylinder_radius_max_m);
  range("cylinder_height_min_m", c.cylinder_height_min_m, "cylinder_height_max_m", c.cylinder_height_max_m);
  range("reach_min_m", c.reach_min_m, "reach_max_m", c.reach_max_m);
  range("density_min_kg_m3", c.density_min_kg_m3, "density_max_kg_m3", c.density_max_kg_m3);
  range("mass_min_kg", c.mass_min_kg, "mass_max_kg", c.mass_max_kg);
  range("friction_min", c.friction_min, "friction_max", c.friction_max);
  if (!(c.unreachable_min_m > c.reach_max_m)) where.Fail("unreachable_min_m", "must be > reach_max_m");
}

GeneratorResult GenerateScene(const GeneratorConfig& config, std::uint64_t seed, const WorldSpec& world) {
  ValidateConfig(config, "generator");
  Generator g(config, seed, world);
  return g.Run(seed);
}

}  // namespace declutter::sim
