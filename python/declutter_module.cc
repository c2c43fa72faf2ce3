// The `declutter` Python module (pybind11): the clearing loop as a steppable environment (Env) and
// the stages for scripting (render, segment, predicates, plan, validate, scene generation).
//
// Env runs exactly the CLI's episode (tools/sim_episode.h: the same world, Kinect seed, backend,
// executor and record header); each step is the executor's Act + Observe. Arrays are numpy views of
// the observation's own memory (no copy on access); an observation copies its frame out of the
// executor once, because the executor reuses its buffers on the next step. C++ errors arrive as
// declutter.BadInput (a ValueError: bad arguments, files, configs, PDDL, with the CLI's message and
// JSON path) or declutter.Error (a RuntimeError).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/json_reader.h"
#include "common/world_spec.h"
#include "control/executor.h"
#include "pddl/parser.h"
#include "pddl/plan.h"
#include "pddl/planner.h"
#include "perception/polygon_2d.h"
#include "perception/tabletop.h"
#include "planning/backtracking.h"
#include "planning/gripper_model.h"
#include "planning/predicates.h"
#include "planning/symbolic_state.h"
#include "planning/table_problem.h"
#include "sim/kinect.h"
#include "sim/scene_generator.h"
#include "sim/scene_io.h"
#include "sim/world.h"
#include "tools/episode_seed.h"
#include "tools/sim_episode.h"

namespace py = pybind11;
using namespace declutter;

namespace {

// ---------------------------------------------------------------------------------------------
// JSON <-> Python. Records go to Python directly (no `json` module: importing it alone cost a
// process 14 ms of CPU, 1% of a two-step episode), giving what json.loads(j.dump()) gives: dicts in
// the record's key order, int for integers, float for numbers (the same double: dump round-trips),
// None for null and for a non-finite number (dump writes those as null, and so does episode.json).
// Configs and scene dicts come in through json.dumps (once per call, not per step).

py::object ToPy(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::null: return py::none();
    case T::boolean: return py::bool_(j.get<bool>());
    case T::number_integer: return py::int_(j.get<std::int64_t>());
    case T::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case T::number_float: {
      const double x = j.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());
    }
    case T::string: return py::str(j.get_ref<const std::string&>());
    case T::array: {
      py::list l(j.size());
      std::size_t i = 0;
      for (const auto& v : j) l[i++] = ToPy(v);
      return std::move(l);
    }
    case T::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = ToPy(it.value());
      return std::move(d);
    }
    default: throw Error("declutter: a record value of JSON type " + std::string(j.type_name()) + " has no Python form");
  }
}

nlohmann::json FromPy(const py::handle& o, const std::string& what) {
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(o).cast<std::string>();
  } catch (const py::error_already_set& e) {
    throw BadInput(what + ": not JSON-serialisable: " + std::string(e.what()));
  }
  return nlohmann::json::parse(text);
}

// ---------------------------------------------------------------------------------------------
// Arrays: views of memory owned by `owner` (a Python object that keeps it alive).

template <typename T>
py::array View(std::vector<ssize_t> shape, const T* data, py::handle owner) {
  std::vector<ssize_t> strides(shape.size());
  ssize_t s = sizeof(T);
  for (int i = static_cast<int>(shape.size()) - 1; i >= 0; --i) {
    strides[i] = s;
    s *= shape[i];
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  // Read-only: the arrays show what the robot saw; writing into them would change nothing anyway.
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// A frame and what is derived from it: depth, RGB, labels, the point cloud in B. The cloud is
// built on first use (under the GIL), so a step whose observer never reads it does not pay for it.
struct Frame {
  perception::DepthFrame frame;

  explicit Frame(perception::DepthFrame f) : frame(std::move(f)) {}
  const std::vector<double>& cloud() {
    BuildCloud();
    return cloud_;
  }
  const std::vector<std::int32_t>& cloud_pixels() {
    BuildCloud();
    return cloud_pixels_;
  }
  int width() const { return frame.intrinsics.width; }
  int height() const { return frame.intrinsics.height; }

 private:
  void BuildCloud() {
    if (cloud_built_) return;
    const auto& K = frame.intrinsics;
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const float z = frame.depth_m[static_cast<std::size_t>(v) * K.width + u];
        if (!std::isfinite(z)) continue;
        const Eigen::Vector3d p_C((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z);
        const Eigen::Vector3d p_B = frame.X_BC * p_C;
        cloud_.insert(cloud_.end(), {p_B.x(), p_B.y(), p_B.z()});
        cloud_pixels_.push_back(v * K.width + u);
      }
    cloud_built_ = true;
  }
  bool cloud_built_ = false;
  std::vector<double> cloud_;  // N x 3, valid pixels in row-major order, frame B
  std::vector<std::int32_t> cloud_pixels_;
};

py::array Matrix(const Eigen::Matrix3d& m) {
  py::array_t<double> a({3, 3});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return a;
}
py::array Vec(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}
py::array Pose(const Eigen::Isometry3d& X) {
  py::array_t<double> a({4, 4});
  auto r = a.mutable_unchecked<2>();
  const Eigen::Matrix4d m = X.matrix();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r(i, j) = m(i, j);
  return a;
}

// One segmented (or ground-truth) object. Its points, hull vertices and triangles are views of its
// own copy of the perceived object (Eigen's 3-vectors are packed: N x 3 row-major); the footprint, the
// convex outline of the hull projected on the table plane (counter-clockwise, seen from above), is
// computed on first use (under the GIL) and kept, so a step whose caller reads no object pays for none.
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "points_B / hull vertices are read as N x 3 doubles");
static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(std::int32_t), "hull triangles are read as T x 3 int32");

struct Object {
  perception::TabletopObject object;

  explicit Object(perception::TabletopObject o) : object(std::move(o)) {}
  const double* points() const { return object.points_B.empty() ? nullptr : object.points_B.front().data(); }
  const double* hull_vertices() const { return object.hull.vertices.empty() ? nullptr : object.hull.vertices.front().data(); }
  const std::int32_t* hull_triangles() const {
    return object.hull.triangles.empty() ? nullptr : object.hull.triangles.front().data();
  }
  const std::vector<double>& footprint() {
    if (!footprint_built_) {
      footprint_ = Footprint(object.hull.vertices);
      footprint_built_ = true;
    }
    return footprint_;
  }

 private:
  // The convex outline of the hull's vertices in the table plane: K x 2, counter-clockwise.
  static std::vector<double> Footprint(const std::vector<Eigen::Vector3d>& vertices) {
    std::vector<Eigen::Vector2d> q;
    for (const auto& p : vertices) q.emplace_back(p.x(), p.y());
    std::vector<double> out;
    for (const auto& p : perception::ConvexHull2d(std::move(q))) out.insert(out.end(), {p.x(), p.y()});
    return out;
  }
  bool footprint_built_ = false;
  std::vector<double> footprint_;
};

std::vector<std::shared_ptr<Object>> Objects(const perception::TabletopScene& scene) {
  std::vector<std::shared_ptr<Object>> out;
  for (const auto& o : scene.objects) out.push_back(std::make_shared<Object>(o));
  return out;
}

std::string FactText(const planning::Fact& f) {
  std::string text = "(" + f.atom.predicate;
  for (const auto& a : f.atom.args) text += " " + a;
  return text + ")";
}

py::list Facts(const planning::SymbolicState& state) {
  py::list facts;
  for (const auto& f : state.facts) {
    py::dict d;
    d["fact"] = FactText(f);
    d["predicate"] = f.atom.predicate;
    d["args"] = f.atom.args;
    d["reason"] = f.reason;
    facts.append(d);
  }
  return facts;
}

// What an Env step returns: the frame, the objects and the symbolic state of the step about to be
// acted on (or of the last step, once the episode is over).
struct Observation {
  std::shared_ptr<Frame> frame;  // null where nothing was sensed
  std::vector<std::shared_ptr<Object>> objects;
  std::shared_ptr<planning::SymbolicState> state;  // null before the predicates ran
  nlohmann::json step = nlohmann::json::object();
  std::optional<control::Action> chosen;
  int relaxation_rung = 0;
};

py::object FrameArray(const std::shared_ptr<Frame>& f, py::handle owner, const std::string& which) {
  if (!f) return py::none();
  const ssize_t h = f->height(), w = f->width();
  if (which == "depth") return View<float>({h, w}, f->frame.depth_m.data(), owner);
  if (which == "rgb") return f->frame.rgb.empty() ? py::object(py::none()) : View<std::uint8_t>({h, w, 3}, f->frame.rgb.data(), owner);
  if (which == "labels")
    return f->frame.labels.empty() ? py::object(py::none()) : View<std::int32_t>({h, w}, f->frame.labels.data(), owner);
  if (which == "cloud") return View<double>({static_cast<ssize_t>(f->cloud().size() / 3), 3}, f->cloud().data(), owner);
  return View<std::int32_t>({static_cast<ssize_t>(f->cloud_pixels().size())}, f->cloud_pixels().data(), owner);
}

// ---------------------------------------------------------------------------------------------
// Scenes: a path, a scene dict (the scene file's JSON) or nothing.

sim::Scene SceneArg(const py::object& scene, const std::string& where) {
  if (py::isinstance<py::str>(scene)) return sim::LoadScene(scene.cast<std::string>());
  if (py::isinstance<py::dict>(scene)) return sim::SceneFromJson(FromPy(scene, where), where, DefaultWorldSpec());
  throw BadInput(where + ": a scene file path or a scene dict (the scene file's JSON), got " +
                 py::str(scene.get_type()).cast<std::string>());
}

sim::GeneratorResult Generate(int objects, std::uint64_t seed, const std::string& object_set,
                              std::optional<double> too_wide, const std::string& where) {
  const sim::ObjectSet set = sim::ObjectSetFromString(object_set, where + " object_set");
  if (set == sim::ObjectSet::kThesis && too_wide)
    throw BadInput(where + ": too_wide shapes the default object set; the thesis set has its own objects");
  if (objects < 1 || objects > 20) throw BadInput(where + ": objects must be in 1..20, got " + std::to_string(objects));
  sim::GeneratorConfig gen = sim::GeneratorDefaults(set);
  gen.num_objects = objects;
  if (too_wide) {
    if (!(*too_wide >= 0 && *too_wide <= 1))
      throw BadInput(where + ": too_wide must be in [0, 1] (got " + std::to_string(*too_wide) + ")");
    gen.too_wide_fraction = *too_wide;
  }
  return sim::GenerateScene(gen, seed, DefaultWorldSpec());
}

std::string FormatNumber(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// Env.

class Env {
 public:
  Env(py::object scene, std::optional<int> random, std::uint64_t seed, std::optional<std::string> perception,
      std::optional<std::string> push, std::optional<std::string> planner, std::optional<std::string> search,
      std::optional<int> max_actions, py::object config, bool noise, std::optional<std::string> object_set,
      std::optional<double> too_wide, std::optional<std::string> out, bool images)
      : random_(random), seed_(seed), noise_(noise), object_set_(object_set), too_wide_(too_wide), images_(images) {
    const char* where = "declutter.Env";
    if (scene.is_none() == !random.has_value())
      throw BadInput("declutter.Env: give exactly one of scene=FILE and random=N");
    if (too_wide && !random) throw BadInput("declutter.Env: too_wide shapes a random scene; give random=N with it");
    if (object_set && !random) throw BadInput("declutter.Env: object_set chooses the objects of a random scene; give random=N with it");
    if (!scene.is_none()) {
      scene_ = SceneArg(scene, std::string(where) + " scene");
      if (py::isinstance<py::str>(scene)) scene_path_ = scene.cast<std::string>();
    }
    // The options go on top of the config, as the CLI's do (MergeOptions).
    std::string config_source = "options";
    if (py::isinstance<py::str>(config)) {
      config_path_ = config.cast<std::string>();
      config_json_ = LoadJsonFile(config_path_);
      config_source = config_path_;
    } else if (!config.is_none()) {
      if (!py::isinstance<py::dict>(config)) throw BadInput("declutter.Env config: a dict or a JSON file path");
      config_json_ = FromPy(config, "declutter.Env config");
      config_source = "declutter.Env config";
      config_dict_ = true;
    }
    auto option = [&](const char* key, const std::optional<std::string>& v, const char* flag) {
      if (!v) return;
      config_json_[key] = *v;
      options_ += std::string(" --") + flag + " " + *v;
    };
    option("planner", planner, "planner");
    option("search", search, "search");
    option("perception", perception, "perception");
    option("push", push, "push");
    if (max_actions) {
      if (*max_actions < 1 || *max_actions > 1000)
        throw BadInput("declutter.Env: max_actions must be in 1..1000, got " + std::to_string(*max_actions));
      config_json_["max_actions"] = *max_actions;
      options_ += " --max-actions " + std::to_string(*max_actions);
    }
    config_ = ConfigFromJson<control::ExecutorConfig>(config_json_, config_source);
    if (out) output_.dir = *out;
    output_.images = images;
  }

  Observation& Reset(std::optional<std::uint64_t> seed) {
    if (seed) seed_ = *seed;
    tools::EpisodeSpec spec;
    spec.seed = seed_;
    spec.noise = noise_;
    spec.config = config_;
    spec.config_json = config_json_;
    std::string name;
    if (random_) {
      const sim::GeneratorResult g = Generate(*random_, seed_, object_set_.value_or("default"), too_wide_, "declutter.Env");
      note_ = g.complete ? "" : g.message;
      tools::SetSceneFromRecordText(g.scene, &spec);
    } else {
      tools::SetSceneFromRecordText(scene_, &spec);
    }
    // The CLI command that runs this very episode (its record's "command").
    std::string command = "declutter run";
    if (random_) {
      command += " --random " + std::to_string(*random_) + " --seed " + std::to_string(seed_);
      if (object_set_) command += " --object-set " + *object_set_;
      if (too_wide_) command += " --too-wide " + FormatNumber(*too_wide_);
    } else {
      command += " --scene " + (scene_path_.empty() ? std::string("(a scene dict)") : scene_path_) + " --seed " +
                 std::to_string(seed_);
    }
    command += options_;
    if (!config_path_.empty()) command += " --config " + config_path_;
    if (config_dict_) command += " --config (a config dict)";
    if (!noise_) command += " --noise off";
    if (!output_.dir.empty()) command += " --out " + output_.dir;
    if (images_) command += " --images";
    episode_.reset();
    episode_ = std::make_unique<tools::SimEpisode>(spec, output_, command);
    finished_ = false;
    last_step_ = nlohmann::json();
    if (episode_->executor().Begin(&episode_->record())) episode_->executor().Observe();
    MakeObservation();
    return *obs_;
  }

  std::pair<std::shared_ptr<Observation>, py::dict> Step(std::optional<control::Action> action) {
    Require();
    control::Executor& ex = episode_->executor();
    if (ex.done())
      throw BadInput("declutter.Env.step: the episode is over (outcome " + episode_->record().outcome + "); call reset()");
    const std::size_t steps_before = episode_->record().steps.size();
    ex.Act(action);  // BadInput for an infeasible action: nothing changed
    const auto& steps = episode_->record().steps;
    last_step_ = steps.size() > steps_before ? steps.back() : nlohmann::json();
    if (!ex.done()) ex.Observe();
    MakeObservation();
    py::dict info;
    info["step"] = ToPy(last_step_);
    info["action"] = last_step_.value("action", std::string());
    info["metrics"] = ToPy(episode_->record().metrics);
    info["outcome"] = episode_->record().outcome;
    return {obs_, info};
  }

  std::shared_ptr<Observation> observation() {
    Require();
    return obs_;
  }
  bool done() const { return !episode_ || episode_->executor().done(); }
  std::string outcome() const { return episode_ ? episode_->record().outcome : "not started"; }
  py::object metrics() const { return episode_ ? ToPy(episode_->record().metrics) : py::object(py::dict()); }
  py::object episode() const { return episode_ ? ToPy(episode_->record().ToJson()) : py::object(py::none()); }
  std::string note() const { return note_; }

  std::vector<control::Action> LegalActions() {
    Require();
    return episode_->executor().LegalActions();
  }

  void Record(const std::string& path) {
    Require();
    std::ofstream f(path);
    if (!f) throw BadInput("declutter.Env.record: " + path + ": cannot open for writing");
    f << episode_->record().ToJson().dump(1) << "\n";  // as the CLI's EpisodeWriter writes it
    if (!f) throw Error("declutter.Env.record: " + path + ": write failed");
  }

  const control::ExecutorConfig& config() const { return config_; }

 private:
  void Require() const {
    if (!episode_) throw BadInput("declutter.Env: call reset() first");
  }

  void MakeObservation() {
    control::Executor& ex = episode_->executor();
    const control::StepArtifacts& a = ex.current_artifacts();
    auto obs = std::make_shared<Observation>();
    if (a.frame && !a.frame->depth_m.empty()) obs->frame = std::make_shared<Frame>(*a.frame);
    if (a.scene) obs->objects = Objects(*a.scene);
    if (a.state) obs->state = std::make_shared<planning::SymbolicState>(*a.state);
    obs->step = ex.current_step().is_null() ? nlohmann::json::object() : ex.current_step();
    obs->relaxation_rung = a.relaxation_rung;
    if (const control::Decision* d = ex.decision()) obs->chosen = d->chosen;
    obs_ = obs;
    if (ex.done() && !finished_) {
      finished_ = true;
      const std::string video = episode_->Finish();
      (void)video;
    }
  }

  std::optional<int> random_;
  std::uint64_t seed_;
  bool noise_;
  std::optional<std::string> object_set_;
  std::optional<double> too_wide_;
  bool images_;
  sim::Scene scene_;
  std::string scene_path_, config_path_, options_, note_;
  bool config_dict_ = false;
  nlohmann::json config_json_ = nlohmann::json::object();
  control::ExecutorConfig config_;
  tools::EpisodeOutputOptions output_;
  std::unique_ptr<tools::SimEpisode> episode_;
  std::shared_ptr<Observation> obs_;
  nlohmann::json last_step_;
  bool finished_ = false;
};

// ---------------------------------------------------------------------------------------------
// Lower-level functions.

std::shared_ptr<Frame> Render(const py::object& scene, std::uint64_t seed, bool noise) {
  const sim::Scene s = SceneArg(scene, "declutter.render scene");
  sim::SimWorld world(s);
  sim::KinectConfig config;
  config.noise.enabled = noise;
  sim::SyntheticKinect kinect(world.model(), config, seed);
  return std::make_shared<Frame>(kinect.Capture(world.data()));
}

struct Segmentation {
  perception::SegmentationResult result;
  std::vector<std::shared_ptr<Object>> objects;
};

std::shared_ptr<Segmentation> Segment(const Frame& frame, const py::object& config) {
  perception::SegmentationConfig c;
  if (!config.is_none()) c = ConfigFromJson<perception::SegmentationConfig>(FromPy(config, "declutter.segment config"), "declutter.segment config");
  auto s = std::make_shared<Segmentation>();
  s->result = perception::SegmentTabletop(frame.frame, c);
  s->objects = Objects(s->result.scene);
  return s;
}

struct State {
  planning::SymbolicState state;
  std::string problem_pddl;
};

std::shared_ptr<State> Predicates(const py::object& objects, const py::object& config) {
  perception::TabletopScene scene;
  bool have_table = false;
  if (py::isinstance<Segmentation>(objects)) {
    scene = objects.cast<const Segmentation&>().result.scene;
    have_table = true;
  } else {
    for (const auto& o : objects) {
      if (!py::isinstance<Object>(o))
        throw BadInput("declutter.predicates: objects must be declutter.Object values (from segment() or an observation), got " +
                       py::str(o.get_type()).cast<std::string>());
      scene.objects.push_back(o.cast<const Object&>().object);
    }
  }
  (void)have_table;
  planning::PredicateConfig c = control::ExecutorPredicateDefaults();
  if (!config.is_none())
    c = ConfigFromJson(FromPy(config, "declutter.predicates config"), "declutter.predicates config",
                       control::ExecutorPredicateDefaults());
  const planning::GripperModel gripper(DefaultGripperDimensions());
  auto st = std::make_shared<State>();
  st->state = planning::ComputeSymbolicState(scene, gripper, c);
  st->problem_pddl = planning::WriteProblemPddl(planning::ToProblem(st->state));
  return st;
}

py::dict Plan(const std::string& domain, const std::string& problem, const std::string& search, double time_limit_s) {
  const auto& names = pddl::BuiltinPlannerNames();
  if (std::find(names.begin(), names.end(), search) == names.end() && search.rfind("fast-downward", 0) != 0) {
    std::string list;
    for (const auto& n : names) list += " " + n;
    throw BadInput("declutter.plan: search must be one of" + list + " or fast-downward-*, got " + search);
  }
  if (!(time_limit_s > 0)) throw BadInput("declutter.plan: time_limit_s must be > 0");
  std::unique_ptr<pddl::Planner> planner = pddl::MakePlanner(search);
  pddl::PlanningInput input;
  input.domain_text = domain;
  input.problem_text = problem;
  pddl::SearchLimits limits;
  limits.time_limit_s = time_limit_s;
  pddl::PlanResult r;
  {
    py::gil_scoped_release release;
    r = planner->Solve(input, limits);
  }
  if (r.status == pddl::PlanStatus::kInvalidInput) throw BadInput(r.message);
  py::dict d;
  d["status"] = pddl::ToString(r.status);
  std::vector<std::string> steps;
  for (const auto& s : r.steps) steps.push_back(s.Text());
  d["steps"] = steps;
  d["cost"] = r.cost;
  d["proven_optimal"] = r.proven_optimal;
  d["time_s"] = r.total_time_s;
  d["message"] = r.message;
  return d;
}

py::dict Validate(const std::string& domain_text, const std::string& problem_text, const py::object& plan) {
  const pddl::PddlDomain domain = pddl::ParseDomain(domain_text, "domain.pddl");
  const pddl::PddlProblem problem = pddl::ParseProblem(problem_text, "problem.pddl", domain);
  std::string text;
  if (py::isinstance<py::str>(plan)) {
    text = plan.cast<std::string>();
  } else {
    for (const auto& s : plan) text += s.cast<std::string>() + "\n";
  }
  const pddl::ParsedPlan parsed = pddl::ParseSasPlan(text, "plan");
  const pddl::PlanValidation v = pddl::ValidatePlan(domain, problem, parsed.steps);
  py::dict d;
  d["valid"] = v.valid;
  d["cost"] = v.cost;
  d["failed_step"] = v.failed_step;
  d["error"] = v.error;
  return d;
}

std::string ActionRepr(const control::Action& a) {
  if (a.is_grasp()) return "Grasp(object=" + std::to_string(a.object.value()) + ")";
  return "Push(object=" + std::to_string(a.object.value()) + ", direction=" + std::to_string(a.direction) +
         ", length_m=" + FormatNumber(a.length_m) + ")";
}

// Action, and its constructors Grasp and Push.
void BindActions(py::module_& m) {
  py::class_<control::Action>(m, "Action", "A grasp of object k, or a push of object k along its direction d.")
      .def_property_readonly("type", [](const control::Action& a) { return a.is_grasp() ? "grasp" : "push"; })
      .def_property_readonly("object", [](const control::Action& a) { return a.object.value(); })
      .def_readonly("direction", &control::Action::direction, "push: 0..3 (dir1..dir4 of the PDDL); -1 for a grasp")
      .def_readonly("length_m", &control::Action::length_m, "push: its length (0: the planner's)")
      .def_property_readonly("direction_B", [](const control::Action& a) { return Vec(a.direction_B); })
      .def_property_readonly("text", &control::Action::Text, "the PDDL text, e.g. '(push o3 dir2)'")
      .def("__repr__", &ActionRepr)
      .def("__eq__", [](const control::Action& a, const control::Action& b) {
        return a.type == b.type && a.object == b.object && a.direction == b.direction && a.length_m == b.length_m;
      });
  m.def("Grasp", [](int object) {
        if (object < 0) throw BadInput("declutter.Grasp: object must be an id >= 0, got " + std::to_string(object));
        return control::Action::Grasp(ObjectId(object));
      }, py::arg("object"), "A grasp of object `object` (its id: obs.objects[i].id).");
  m.def("Push", [](int object, int direction, double length_m) {
        if (object < 0) throw BadInput("declutter.Push: object must be an id >= 0, got " + std::to_string(object));
        if (direction < 0 || direction > 3) throw BadInput("declutter.Push: direction must be 0..3, got " + std::to_string(direction));
        if (!(length_m >= 0)) throw BadInput("declutter.Push: length_m must be >= 0 (0: the planner's length)");
        return control::Action::Push(ObjectId(object), direction, length_m);
      }, py::arg("object"), py::arg("direction"), py::arg("length_m") = 0.0,
      "A push of object `object` along its push direction `direction` (0..3); length_m 0: the planner's length.");
}

// Frame (a depth frame) and Object (an object on the table).
void BindFrameAndObject(py::module_& m) {
  py::class_<Frame, std::shared_ptr<Frame>>(m, "Frame", "A depth frame (synthetic Kinect); arrays are read-only views.")
      .def_property_readonly("depth", [](py::object self) { return FrameArray(self.cast<std::shared_ptr<Frame>>(), self, "depth"); },
                             "float32 H x W planar depth [m], NaN where invalid")
      .def_property_readonly("rgb", [](py::object self) { return FrameArray(self.cast<std::shared_ptr<Frame>>(), self, "rgb"); },
                             "uint8 H x W x 3, or None")
      .def_property_readonly("labels", [](py::object self) { return FrameArray(self.cast<std::shared_ptr<Frame>>(), self, "labels"); },
                             "int32 H x W ground-truth object ids (negative: table, background...), or None")
      .def_property_readonly("cloud", [](py::object self) { return FrameArray(self.cast<std::shared_ptr<Frame>>(), self, "cloud"); },
                             "float64 N x 3 points of the valid pixels in the robot base frame B [m]")
      .def_property_readonly("cloud_pixels", [](py::object self) { return FrameArray(self.cast<std::shared_ptr<Frame>>(), self, "pixels"); },
                             "int32 N: the pixel index (v * W + u) of each cloud point")
      .def_property_readonly("X_BC", [](const Frame& f) { return Pose(f.frame.X_BC); }, "camera pose in B (4 x 4)")
      .def_property_readonly("intrinsics", [](const Frame& f) {
        const auto& k = f.frame.intrinsics;
        py::dict d;
        d["width"] = k.width; d["height"] = k.height; d["fx"] = k.fx; d["fy"] = k.fy; d["cx"] = k.cx; d["cy"] = k.cy;
        return d;
      });

  py::class_<Object, std::shared_ptr<Object>>(m, "Object", "An object on the table (segmented, or from ground truth).")
      .def_property_readonly("id", [](const Object& o) { return o.object.id.value(); })
      .def_property_readonly("name", [](const Object& o) { return planning::ObjectName(o.object.id); })
      .def_property_readonly("centroid", [](const Object& o) { return Vec(o.object.centroid_B); })
      .def_property_readonly("points", [](py::object self) {
        const auto& o = self.cast<const Object&>();
        return View<double>({static_cast<ssize_t>(o.object.points_B.size()), 3}, o.points(), self);
      }, "float64 N x 3 in B")
      .def_property_readonly("hull_vertices", [](py::object self) {
        const auto& o = self.cast<const Object&>();
        return View<double>({static_cast<ssize_t>(o.object.hull.vertices.size()), 3}, o.hull_vertices(), self);
      }, "float64 V x 3: the convex hull's vertices in B")
      .def_property_readonly("hull_triangles", [](py::object self) {
        const auto& o = self.cast<const Object&>();
        return View<std::int32_t>({static_cast<ssize_t>(o.object.hull.triangles.size()), 3}, o.hull_triangles(), self);
      }, "int32 T x 3 vertex indices, counter-clockwise seen from outside")
      .def_property_readonly("footprint", [](py::object self) {
        const auto& f = self.cast<Object&>().footprint();
        return View<double>({static_cast<ssize_t>(f.size() / 2), 2}, f.data(), self);
      }, "float64 K x 2: the hull's outline on the table (x, y in B), counter-clockwise")
      .def_property_readonly("box_center", [](const Object& o) { return Vec(o.object.box.center_B); })
      .def_property_readonly("box_axes", [](const Object& o) { return Matrix(o.object.box.axes_B); })
      .def_property_readonly("box_extents", [](const Object& o) { return Vec(o.object.box.extents_m); })
      .def("__repr__", [](const Object& o) {
        return "Object(id=" + std::to_string(o.object.id.value()) + ", points=" + std::to_string(o.object.points_B.size()) + ")";
      });
}

// What a step sensed and decided: Observation, Segmentation, State.
void BindObservations(py::module_& m) {
  py::class_<Observation, std::shared_ptr<Observation>>(m, "Observation",
                                                        "What the robot sensed and decided at one step; arrays are read-only views.")
      .def_property_readonly("depth", [](py::object self) { return FrameArray(self.cast<const Observation&>().frame, self, "depth"); })
      .def_property_readonly("rgb", [](py::object self) { return FrameArray(self.cast<const Observation&>().frame, self, "rgb"); })
      .def_property_readonly("labels", [](py::object self) { return FrameArray(self.cast<const Observation&>().frame, self, "labels"); })
      .def_property_readonly("cloud", [](py::object self) { return FrameArray(self.cast<const Observation&>().frame, self, "cloud"); })
      .def_property_readonly("frame", [](const Observation& o) { return o.frame; })
      .def_readonly("objects", &Observation::objects)
      .def_property_readonly("facts", [](const Observation& o) { return o.state ? Facts(*o.state) : py::list(); },
                             "the predicates with the check behind each: dicts with fact, predicate, args, reason")
      .def_property_readonly("plan", [](const Observation& o) {
        return o.step.contains("plan") ? ToPy(o.step["plan"]) : py::object(py::list());
      }, "the plan after IK backtracking, PDDL texts (its first action is `chosen`)")
      .def_property_readonly("chosen", [](const Observation& o) { return o.chosen; },
                             "the declutter policy's action for this step (None once the episode is over)")
      .def_readonly("relaxation_rung", &Observation::relaxation_rung)
      .def_property_readonly("step", [](const Observation& o) { return ToPy(o.step); }, "the step's record so far");

  py::class_<Segmentation, std::shared_ptr<Segmentation>>(m, "Segmentation")
      .def_property_readonly("status", [](const Segmentation& s) { return perception::ToString(s.result.status); })
      .def_property_readonly("message", [](const Segmentation& s) { return s.result.message; })
      .def_readonly("objects", &Segmentation::objects)
      .def_property_readonly("table_normal", [](const Segmentation& s) { return Vec(s.result.scene.table.normal_B); })
      .def_property_readonly("table_offset", [](const Segmentation& s) { return s.result.scene.table.offset_m; });

  py::class_<State, std::shared_ptr<State>>(m, "State", "The symbolic state: facts with reasons, geometry, the PDDL problem.")
      .def_property_readonly("facts", [](const State& s) { return Facts(s.state); })
      .def_readonly("problem_pddl", &State::problem_pddl)
      .def_property_readonly("objects", [](const State& s) {
        py::list l;
        for (const auto& so : s.state.objects) {
          py::dict d;
          d["id"] = so.id.value();
          d["name"] = so.name;
          d["graspable"] = so.geometry.grasp.graspable;
          d["grasp_reason"] = so.geometry.grasp.reason;
          py::list pushes;
          for (const auto& p : so.geometry.push) {
            py::dict pd;
            pd["direction_B"] = Vec(p.direction_B);
            pd["length_m"] = p.length_m;
            pd["cost"] = p.cost;
            pushes.append(pd);
          }
          d["pushes"] = pushes;
          l.append(d);
        }
        return l;
      });
}

// Env: one episode stepped from Python.
void BindEnv(py::module_& m) {
  py::class_<Env>(m, "Env",
                  "One clearing episode in the simulator, stepped from Python: the same episode as `declutter run`.\n\n"
                  "Env(scene=FILE or dict | random=N, seed=0, perception='depth'|'ground-truth', push=, planner=, search=,\n"
                  "    max_actions=, config=dict or FILE, noise=True, object_set=, too_wide=, out=DIR, images=False)")
      .def(py::init<py::object, std::optional<int>, std::uint64_t, std::optional<std::string>, std::optional<std::string>,
                    std::optional<std::string>, std::optional<std::string>, std::optional<int>, py::object, bool,
                    std::optional<std::string>, std::optional<double>, std::optional<std::string>, bool>(),
           py::arg("scene") = py::none(), py::arg("random") = py::none(), py::arg("seed") = 0,
           py::arg("perception") = py::none(), py::arg("push") = py::none(), py::arg("planner") = py::none(),
           py::arg("search") = py::none(), py::arg("max_actions") = py::none(), py::arg("config") = py::none(),
           py::arg("noise") = true, py::arg("object_set") = py::none(), py::arg("too_wide") = py::none(),
           py::arg("out") = py::none(), py::arg("images") = false)
      .def("reset", [](Env& e, std::optional<std::uint64_t> seed) { e.Reset(seed); return e.observation(); },
           py::arg("seed") = py::none(), "Starts a new episode (seed: the scene's for random=N, and the sensor noise's).")
      .def("step", &Env::Step, py::arg("action") = py::none(),
           "Executes `action` (None: the declutter policy's own choice) and senses again: (obs, info).")
      .def("legal_actions", &Env::LegalActions,
           "The actions whose PDDL preconditions hold in the current state (not yet checked by IK).")
      .def_property_readonly("observation", &Env::observation)
      .def_property_readonly("done", &Env::done)
      .def_property_readonly("outcome", &Env::outcome)
      .def_property_readonly("metrics", &Env::metrics)
      .def_property_readonly("episode", &Env::episode, "the whole record (episode.json) as a dict")
      .def_property_readonly("note", &Env::note)
      .def("record", &Env::Record, py::arg("path"), "Writes the record as `declutter run` writes episode.json.");
}

// The pipeline's stages as functions: render, segment, predicates, plan, validate; scenes.
void BindFunctions(py::module_& m) {
  m.def("render", &Render, py::arg("scene"), py::arg("seed") = 0, py::arg("noise") = true,
        "One synthetic Kinect frame of a scene (file path or scene dict), as `declutter render`.");
  m.def("segment", &Segment, py::arg("frame"), py::arg("config") = py::none(),
        "Tabletop segmentation of a frame (config: the executor config's \"segmentation\" fields).");
  m.def("predicates", &Predicates, py::arg("objects"), py::arg("config") = py::none(),
        "The symbolic state of objects (a Segmentation or a list of Object); config: \"predicates\" fields.");
  m.def("plan", &Plan, py::arg("domain"), py::arg("problem"), py::arg("search") = "astar", py::arg("time_limit_s") = 10.0,
        "Solves PDDL texts with a built-in planner: dict with status, steps, cost, message.");
  m.def("validate", &Validate, py::arg("domain"), py::arg("problem"), py::arg("plan"),
        "Validates a plan (sas_plan text or a list of step texts) against PDDL texts.");
  m.def("table_clearing_domain", &planning::TableClearingDomainPddl, "The table-clearing domain's PDDL text.");
  m.def("generate_scene", [](int objects, std::uint64_t seed, const std::string& object_set, std::optional<double> too_wide) {
        const sim::GeneratorResult g = Generate(objects, seed, object_set, too_wide, "declutter.generate_scene");
        return ToPy(ParseJson(sim::SceneToText(g.scene), "scene"));
      }, py::arg("objects"), py::arg("seed") = 0, py::arg("object_set") = "default", py::arg("too_wide") = py::none(),
      "A random settled scene as a scene dict (the scene file's JSON), as `declutter scene generate`.");
  m.def("load_scene", [](const std::string& path) { return ToPy(ParseJson(sim::SceneToText(sim::LoadScene(path)), "scene")); },
        py::arg("path"), "Reads and checks a scene file; returns its dict.");
}

}  // namespace

PYBIND11_MODULE(declutter, m) {
  m.doc() =
      "declutter: table clearing by push and grasp (WAM arm, MuJoCo, synthetic Kinect, PCL, PDDL).\n\n"
      "    env = declutter.Env(scene='scenes/stack.json', perception='ground-truth')\n"
      "    obs = env.reset(seed=0)\n"
      "    while not env.done:\n"
      "        obs, info = env.step()          # the declutter policy's own action\n"
      "    env.record('episode.json')          # the same record as `declutter run`\n";

  // Exceptions: BadInput is a ValueError (bad arguments, files, configs, PDDL), Error a RuntimeError.
  // (Translators are tried last registered first: BadInput, the subclass, after Error.)
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  py::register_exception<BadInput>(m, "BadInput", PyExc_ValueError);

  // The classes are registered before the functions whose signatures name them.
  BindActions(m);
  BindFrameAndObject(m);
  BindObservations(m);
  BindEnv(m);
  BindFunctions(m);
}
