#include "control/executor.h"
#include "control/push_loop_guard.h"
#include "control/step_record.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/hash.h"
#include "common/json_reader.h"
#include "control/episode_metrics.h"
#include "control/object_tracker.h"
#include "planning/backtracking.h"
#include "planning/gripper_model.h"
#include "pddl/grounder.h"
#include "pddl/parser.h"
#include "pddl/planner.h"

namespace declutter::control {

const char* ToString(PushMode mode) { return EnumName(mode); }

const char* ToString(PerceptionMode mode) { return EnumName(mode); }

const char* ToString(EpisodeOutcome outcome) {
  switch (outcome) {
    case EpisodeOutcome::kCleared: return "cleared";
    case EpisodeOutcome::kMissedObjects: return "missed_objects";
    case EpisodeOutcome::kNoPlan: return "no_plan";
    case EpisodeOutcome::kActionBudget: return "action_budget";
    case EpisodeOutcome::kRepeatedState: return "repeated_state";
    case EpisodeOutcome::kWallTimeBudget: return "wall_time_budget";
    case EpisodeOutcome::kSimTimeBudget: return "sim_time_budget";
    case EpisodeOutcome::kPerceptionFailed: return "perception_failed";
    case EpisodeOutcome::kBackendFailure: return "backend_failure";
  }
  return "?";
}

void ExecutorConfig::CheckRelations(const ExecutorConfig& c, const ConfigPath& where) {
  double tolerance = c.predicates.contact_tolerance_m, clearance = c.predicates.grasp_clearance_m;
  const ConfigPath rungs = where.Field("relaxations");
  for (std::size_t i = 0; i < c.relaxations.size(); ++i) {
    const Relaxation& r = c.relaxations[i];
    if (!(r.contact_tolerance_m >= tolerance))
      rungs.Index(i).Fail("contact_tolerance_m", "must be >= the rung before (" + std::to_string(tolerance) + " m)");
    if (!(r.grasp_clearance_m >= 0 && r.grasp_clearance_m <= clearance))
      rungs.Index(i).Fail("grasp_clearance_m", "must be in [0, the rung before (" + std::to_string(clearance) + " m)]");
    tolerance = r.contact_tolerance_m;
    clearance = r.grasp_clearance_m;
  }
}

nlohmann::json EpisodeRecord::ToJson() const {
  nlohmann::json j = header;
  j["outcome"] = outcome;
  j["metrics"] = metrics;
  j["first_plan"] = first_plan;
  j["executed"] = executed;
  j["steps"] = steps;
  return j;
}

Executor::Executor(Backend* backend, const GroundTruth* ground_truth, const Kinematics* kinematics, WorldSpec world,
                   ExecutorConfig config)
    : backend_(backend), ground_truth_(ground_truth), kinematics_(kinematics), world_(std::move(world)),
      config_(std::move(config)) {
  DECLUTTER_THROW_UNLESS(backend_ != nullptr);
  DECLUTTER_THROW_UNLESS(kinematics_ != nullptr);
  if (config_.perception == PerceptionMode::kGroundTruth && !ground_truth_)
    throw BadInput("executor: perception mode ground-truth needs a backend with ground truth (the simulator)");
  ValidateConfig(config_, "executor config");
}

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int DirectionIndex(const std::string& name) {
  const auto& names = planning::DirectionNames();
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return static_cast<int>(k);
  return -1;
}

// The true object nearest to a perceived centroid, among those on the table (3-D distance, so that
// the top and the bottom of a stack are told apart).
ObjectId NearestTrueObject(const std::vector<TrueObject>& truth, const Eigen::Vector3d& p_B) {
  ObjectId best;
  double best_d = 0.10;  // farther than this: no match
  for (const auto& t : truth) {
    if (t.place != ObjectPlace::kOnTable) continue;
    const double d = (t.X_BO.translation() - p_B).norm();
    if (d < best_d) {
      best_d = d;
      best = t.id;
    }
  }
  return best;
}

// Adds `seconds` to the episode's total for `stage` and records it in the step as `key`.
void AddTime(const char* stage, const char* key, double seconds, std::map<std::string, double>* totals,
             nlohmann::json* step) {
  (*totals)[stage] += seconds;
  (*step)[key] = seconds;
}

nlohmann::json TrueStateJson(const std::vector<TrueObject>& truth) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& t : truth) {
    const char* place = t.place == ObjectPlace::kOnTable ? "table" : t.place == ObjectPlace::kInBin ? "bin" : "off_table";
    const Eigen::Quaterniond q(t.X_BO.linear());
    a.push_back({{"id", t.id.value()}, {"position_m", ToJson(Eigen::Vector3d(t.X_BO.translation()))},
                 {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}}, {"place", place}, {"upright", t.upright}});
  }
  return a;
}

// A coarse signature of the object layout, for repeated-state detection (2 cm grid, sorted).
std::string LayoutSignature(const perception::TabletopScene& scene) {
  std::vector<std::string> cells;
  for (const auto& o : scene.objects) {
    std::ostringstream os;
    os << std::lround(o.centroid_B.x() / 0.02) << "," << std::lround(o.centroid_B.y() / 0.02) << ","
       << std::lround(o.centroid_B.z() / 0.02);
    cells.push_back(os.str());
  }
  std::sort(cells.begin(), cells.end());
  std::string s;
  for (const auto& c : cells) s += c + ";";
  return s;
}

}  // namespace

planning::Feasibility Executor::CheckAction(const planning::SymbolicState& state, const pddl::PlanStep& action,
                                            const JointVector& q_now, int drops, double pregrasp_distance_m,
                                            std::map<std::string, MotionResult>* motions, double push_length_m) const {
  planning::Feasibility verdict;
  const planning::SymbolicObject* object = action.args.empty() ? nullptr : state.FindObject(action.args[0]);
  if (!object) {
    verdict = {false, "unknown object"};
  } else if (action.action == "grasp") {
    const planning::GraspGeometry& g = object->geometry.grasp;
    if (!g.graspable) {
      verdict = {false, "not graspable: " + g.reason};
    } else {
      // The two fingers are interchangeable: the grasp turned by 180 deg about the approach axis
      // is the same grasp, and the arm may reach one and not the other (wrist limits).
      GraspTarget target;
      target.X_BG = g.X_BG;
      target.pregrasp_distance_m = (g.X_BG.translation() - g.X_BG_pregrasp.translation()).norm();
      target.drop_offset_m = world_.bin.DropOffset(drops);
      MotionResult m = PlanGrasp(*kinematics_, world_, target, q_now, config_.motion);
      if (!m.ok()) {
        GraspTarget turned = target;
        turned.X_BG.linear() = g.X_BG.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        MotionResult m2 = PlanGrasp(*kinematics_, world_, turned, q_now, config_.motion);
        if (m2.ok()) m = std::move(m2);
      }
      verdict = {m.ok(), m.ok() ? "" : m.segment + ": " + m.reason};
      (*motions)[action.Text()] = std::move(m);
    }
  } else if (action.action == "push" && action.args.size() == 2) {
    const int k = DirectionIndex(action.args[1]);
    if (k < 0 || config_.push == PushMode::kOff) {
      verdict = {false, config_.push == PushMode::kOff ? "pushes are off" : "unknown direction"};
    } else {
      const planning::PushGeometry& p = object->geometry.push[k];
      PushTarget target;
      target.X_BG_start = p.X_BG_start;
      target.direction_B = p.direction_B;
      const double length_m = push_length_m > 0 ? push_length_m : p.length_m;
      target.push_length_m = length_m;
      target.gap_m = p.gap_m;
      if (object->geometry.grasp.graspable) {
        GraspTarget future;
        Eigen::Isometry3d X = object->geometry.grasp.X_BG;
        X.translation() += length_m * p.direction_B;
        future.X_BG = X;
        future.pregrasp_distance_m = pregrasp_distance_m;
        target.future_grasp = future;
      }
      MotionResult m = PlanPush(*kinematics_, world_, target, q_now, config_.motion);
      verdict = {m.ok(), m.ok() ? "" : m.segment + ": " + m.reason};
      (*motions)[action.Text()] = std::move(m);
    }
  } else {
    verdict = {false, "unknown action " + action.action};
  }
  return verdict;
}

Action Action::Grasp(ObjectId object) {
  Action a;
  a.type = Type::kGrasp;
  a.object = object;
  return a;
}

Action Action::Push(ObjectId object, int direction, double length_m) {
  Action a;
  a.type = Type::kPush;
  a.object = object;
  a.direction = direction;
  a.length_m = length_m;
  return a;
}

pddl::PlanStep Action::ToPlanStep() const {
  pddl::PlanStep s;
  s.action = is_grasp() ? "grasp" : "push";
  s.args = {planning::ObjectName(object)};
  if (!is_grasp()) {
    const auto& names = planning::DirectionNames();
    s.args.push_back(direction >= 0 && direction < static_cast<int>(names.size()) ? names[direction]
                                                                                   : "dir?" + std::to_string(direction));
  }
  return s;
}

std::string Action::Text() const { return ToPlanStep().Text(); }

Action ActionFromPlanStep(const pddl::PlanStep& step, const planning::SymbolicState& state) {
  const planning::SymbolicObject* object = step.args.empty() ? nullptr : state.FindObject(step.args[0]);
  if (!object) throw BadInput("action " + step.Text() + ": no such object in the state");
  if (step.action == "grasp" && step.args.size() == 1) return Action::Grasp(object->id);
  if (step.action == "push" && step.args.size() == 2) {
    const int k = DirectionIndex(step.args[1]);
    if (k < 0) throw BadInput("action " + step.Text() + ": unknown direction " + step.args[1]);
    Action a = Action::Push(object->id, k, object->geometry.push[k].length_m);
    a.direction_B = object->geometry.push[k].direction_B;
    return a;
  }
  throw BadInput("action " + step.Text() + ": not a grasp or a push");
}

// Everything an episode carries from phase to phase and step to step.
struct Executor::Episode {
  EpisodeRecord* record = nullptr;
  Clock::time_point t_episode;
  planning::GripperModel gripper{DefaultGripperDimensions()};
  planning::PredicateConfig predicate_config;
  std::unique_ptr<pddl::Planner> planner;
  std::string domain;
  pddl::SearchLimits limits;

  ObjectTracker tracker;
  std::map<std::string, int> layout_seen;
  // Push-loop memory (issue 8, thesis §3.4): per object, where it was before each push since the
  // last grasp, and the push directions forbidden because they would repeat a cycle.
  PushLoopGuard loop_guard;

  int objects_start = 0, removable_start = 0;
  int perceived_start = -1;  // objects perception counted at the first frame (-1: no frame yet)
  int grasps = 0, pushes = 0, failed_grasps = 0, backtracks = 0, disturbances = 0, toppled = 0, loop_breaks = 0,
      failed_executions = 0, relaxed_actions = 0;
  std::map<std::string, double> stage_time_s = {{"sense", 0},    {"segmentation", 0}, {"predicates", 0},
                                                {"planning", 0}, {"motion", 0},       {"execution", 0}};
  double sim_t0 = 0.0;
  EpisodeOutcome outcome = EpisodeOutcome::kActionBudget;
  int budget = 0;
  bool done = false;
  int step = -1;  // the index of the current step

  // The current step: from Sense() to the end of Act().
  nlohmann::json sj;
  StepArtifacts artifacts;
  perception::DepthFrame frame;
  perception::SegmentationResult segmentation;
  perception::TabletopScene scene;
  std::unique_ptr<planning::SymbolicState> state;
  planning::TableClearingProblem problem;  // before backtracking: objects, facts, loop-breaking facts
  planning::BacktrackingResult plan;
  std::map<std::string, MotionResult> motions;
  std::size_t rung = 0;
  Decision decision;
  bool decided = false;

  explicit Episode(double loop_return_distance_m) : loop_guard(loop_return_distance_m) {}
};

Executor::~Executor() = default;

bool Executor::done() const { return !episode_ || episode_->done; }
EpisodeOutcome Executor::outcome() const { return episode_ ? episode_->outcome : EpisodeOutcome::kActionBudget; }
const StepArtifacts& Executor::current_artifacts() const {
  static const StepArtifacts kNone;
  return episode_ ? episode_->artifacts : kNone;
}
const nlohmann::json& Executor::current_step() const {
  static const nlohmann::json kNone;
  return episode_ ? episode_->sj : kNone;
}
const Decision* Executor::decision() const { return episode_ && episode_->decided ? &episode_->decision : nullptr; }

void Executor::UpdateMetrics() {
  Episode& e = *episode_;
  nlohmann::json m = {{"actions", e.grasps + e.pushes}, {"grasps", e.grasps},
                      {"pushes", e.pushes},               {"failed_grasps", e.failed_grasps},
                      {"backtracks", e.backtracks},       {"disturbances", e.disturbances},
                      {"toppled", e.toppled},             {"loop_breaks", e.loop_breaks},
                      {"failed_executions", e.failed_executions}, {"relaxed_actions", e.relaxed_actions},
                      {"wall_time_s", Since(e.t_episode)}};
  if (e.perceived_start >= 0) m["perceived_start"] = e.perceived_start;
  m["sim_time_s"] = ground_truth_ ? ground_truth_->sim_time_s() - e.sim_t0 : 0.0;
  m["stage_time_s"] = e.stage_time_s;
  if (ground_truth_) {
    int removed = 0, removed_removable = 0, on_table = 0, dropped = 0;
    for (const auto& t : ground_truth_->Objects()) {
      removed += t.place == ObjectPlace::kInBin;
      removed_removable += t.place == ObjectPlace::kInBin && t.removable;
      on_table += t.place == ObjectPlace::kOnTable;
      dropped += t.place == ObjectPlace::kOffTable;
    }
    m["objects_start"] = e.objects_start;
    m["removable_start"] = e.removable_start;
    m["removed"] = removed;
    m["removed_removable"] = removed_removable;
    m["left_on_table"] = on_table;
    m["dropped"] = dropped;
  }
  m["plan_edit_distance"] = LevenshteinDistance(e.record->first_plan, e.record->executed);
  e.record->metrics = m;
}

// Record: the episode ends with `outcome` (and `error` in metrics.error when not empty); the final
// record goes to on_step.
void Executor::End(EpisodeOutcome outcome, const std::string& error) {
  Episode& e = *episode_;
  e.outcome = outcome;
  e.done = true;
  e.decided = false;
  UpdateMetrics();
  if (!error.empty()) e.record->metrics["error"] = error;
  e.record->outcome = ToString(outcome);
  if (on_step) on_step(*e.record, StepArtifacts{});
}

// The robot (or the simulation) cannot go on: the record so far stands, with the reason.
void Executor::EndWithBackendFailure(const BackendFailure& failure) {
  Episode& e = *episode_;
  e.outcome = EpisodeOutcome::kBackendFailure;
  e.done = true;
  e.decided = false;
  UpdateMetrics();
  e.record->metrics["error"] = failure.what();
  e.record->outcome = ToString(e.outcome);
  if (on_step) on_step(*e.record, StepArtifacts{});
}

bool Executor::Begin(EpisodeRecord* record) {
  DECLUTTER_THROW_UNLESS(record != nullptr);
  episode_ = std::make_unique<Episode>(config_.loop_return_distance_m);
  Episode& e = *episode_;
  e.record = record;
  e.t_episode = Clock::now();
  e.predicate_config = config_.predicates;
  if (config_.push == PushMode::kFixed) e.predicate_config.geometry.push_length_rule = planning::PushLengthRule::kFixedMultiple;
  e.planner = pddl::MakePlanner(pddl::PlannerName(config_.planner, config_.search), config_.fast_downward_path);
  record->header["planner"] = e.planner->Describe();  // program, version, configuration, encoding
  e.domain = planning::TableClearingDomainPddl();
  e.limits.time_limit_s = config_.planner_time_limit_s;

  const std::vector<TrueObject> truth_start = ground_truth_ ? ground_truth_->Objects() : std::vector<TrueObject>{};
  for (const auto& t : truth_start) {
    e.objects_start += t.place == ObjectPlace::kOnTable;
    e.removable_start += t.place == ObjectPlace::kOnTable && t.removable;
  }
  e.sim_t0 = ground_truth_ ? ground_truth_->sim_time_s() : 0.0;
  e.budget = config_.max_actions;

  // The start counts are in the record before anything moves, so an episode whose process dies
  // early still says what was on its table.
  UpdateMetrics();
  if (on_step) on_step(*record, StepArtifacts{});
  // A home() that is not reached, or a backend that cannot go on (a physics blow-up already at the
  // start), ends the episode as a backend failure with the reason in the record.
  std::string failure;
  try {
    const ExecutionReport home = backend_->home();
    if (!home.reached) failure = "could not reach home: " + home.message;
  } catch (const BackendFailure& f) {
    failure = f.what();
  }
  if (!failure.empty()) {
    EndWithBackendFailure(BackendFailure(failure));
    return false;
  }
  return true;
}

// Sense()'s first stage: the frame from the sensor, its segmentation and the tracked objects into
// the episode's scene (the simulator's with ground-truth perception). False when a perception failure
// ended the episode.
bool Executor::SenseAndSegment() {
  Episode& e = *episode_;
  EpisodeRecord* record = e.record;
  nlohmann::json& sj = e.sj;
  StepArtifacts& artifacts = e.artifacts;
  e.frame = perception::DepthFrame();
  e.segmentation = perception::SegmentationResult();
  e.scene = perception::TabletopScene();
  auto t0 = Clock::now();
  // An unusable frame from the sensor, or a check in the segmentation that this frame fails (the
  // config was validated before the episode), is a perception failure of this step, not bad input.
  std::string sensor_error;
  if (config_.perception == PerceptionMode::kDepth || on_step) {
    try {
      e.frame = backend_->sense();
      artifacts.frame = &e.frame;
    } catch (const SensorFailure& f) {
      sensor_error = std::string("sensor: ") + f.what();
    }
  }
  AddTime("sense", "sense_s", Since(t0), &e.stage_time_s, &sj);
  t0 = Clock::now();
  if (sensor_error.empty() && config_.perception == PerceptionMode::kDepth) {
    try {
      e.segmentation = perception::SegmentTabletop(e.frame, config_.segmentation);
    } catch (const BadInput& f) {
      sensor_error = std::string("segmentation: ") + f.what();
    }
  }
  // (With ground-truth perception the frame is only drawn: the step goes on without it.)
  if (!sensor_error.empty() && config_.perception == PerceptionMode::kDepth) {
    sj["perception"] = {{"status", "sensor_error"}, {"message", sensor_error}};
    record->steps.push_back(sj);
    End(EpisodeOutcome::kPerceptionFailed, sensor_error);
    return false;
  }
  if (config_.perception == PerceptionMode::kDepth) {
    if (e.segmentation.status != perception::PerceptionStatus::kOk) {
      sj["perception"] = {{"status", perception::ToString(e.segmentation.status)}, {"message", e.segmentation.message}};
      record->steps.push_back(sj);
      End(EpisodeOutcome::kPerceptionFailed);
      return false;
    }
    e.scene = e.segmentation.scene;
    artifacts.segmentation = &e.segmentation;
    std::vector<Eigen::Vector3d> centroids;
    for (const auto& o : e.scene.objects) centroids.push_back(o.centroid_B);
    const std::vector<ObjectId> ids = e.tracker.Assign(centroids);
    for (std::size_t i = 0; i < ids.size(); ++i) e.scene.objects[i].id = ids[i];
    sj["perception"] = {{"status", "ok"}, {"objects", e.scene.objects.size()},
                        {"dropped_segments", e.segmentation.dropped.size()}};
  } else {
    e.scene = ground_truth_->Tabletop();
  }
  AddTime("segmentation", "segmentation_s", Since(t0), &e.stage_time_s, &sj);
  return true;
}

// Sense: budgets, frame -> segmentation -> tracked objects; the stop rules that need no plan.
bool Executor::Sense() {
  Episode& e = *episode_;
  EpisodeRecord* record = e.record;
  ++e.step;
  e.artifacts = StepArtifacts{};
  e.sj = nlohmann::json();
  if (Since(e.t_episode) > config_.wall_time_budget_s) {
    End(EpisodeOutcome::kWallTimeBudget);
    return false;
  }
  if (ground_truth_ && ground_truth_->sim_time_s() - e.sim_t0 > config_.sim_time_budget_s) {
    End(EpisodeOutcome::kSimTimeBudget);
    return false;
  }
  e.sj = {{"index", e.step}};
  e.artifacts = StepArtifacts{};
  nlohmann::json& sj = e.sj;
  StepArtifacts& artifacts = e.artifacts;

  if (!SenseAndSegment()) return false;
  artifacts.scene = &e.scene;
  // The budget comes from what perception counts at the first frame, as on the real robot: no
  // decision of the loop reads the simulator's ground truth.
  if (e.perceived_start < 0) e.perceived_start = static_cast<int>(e.scene.objects.size());
  if (e.budget == 0) e.budget = 3 * e.perceived_start + 5;
  nlohmann::json seen = nlohmann::json::array();
  for (const auto& o : e.scene.objects)
    seen.push_back({{"id", o.id.value()}, {"centroid_m", ToJson(o.centroid_B)}, {"points", o.points_B.size()}});
  sj["objects"] = seen;
  if (e.scene.objects.empty()) {
    // Cleared only if the simulator agrees: objects perception did not see (missed, merged into
    // the table, fallen among others) are a failure of their own.
    EpisodeOutcome outcome = EpisodeOutcome::kCleared;
    if (ground_truth_) {
      nlohmann::json left = nlohmann::json::array();
      for (const auto& t : ground_truth_->Objects())
        if (t.place == ObjectPlace::kOnTable) left.push_back(t.id.value());
      if (!left.empty()) {
        sj["missed_objects"] = left;
        outcome = EpisodeOutcome::kMissedObjects;
      }
    }
    record->steps.push_back(sj);
    End(outcome);
    return false;
  }
  // The action budget is checked after sensing, so that an action that cleared the table ends the
  // episode as cleared, not as out of budget.
  if (e.grasps + e.pushes >= e.budget) {
    record->steps.push_back(sj);
    End(EpisodeOutcome::kActionBudget);
    return false;
  }
  if (++e.layout_seen[LayoutSignature(e.scene)] > config_.max_state_repeats) {
    record->steps.push_back(sj);
    End(EpisodeOutcome::kRepeatedState);
    return false;
  }
  return true;
}

namespace {

// Splits the goal's objects into those the planner can remove each on its own (returned) and the
// others (`*left`), in goal order.
std::vector<std::string> ClearableAlone(const planning::TableClearingProblem& problem, const std::string& domain,
                                        pddl::Planner* planner, const pddl::SearchLimits& limits,
                                        std::vector<std::string>* left) {
  std::vector<std::string> clearable;
  for (const auto& o : problem.goal_removed) {
    planning::TableClearingProblem single = problem;
    single.goal_removed = {o};
    pddl::PlanningInput input;
    input.domain_text = domain;
    input.problem_text = planning::WriteProblemPddl(single);
    (planner->Solve(input, limits).status == pddl::PlanStatus::kSolved ? clearable : *left).push_back(o);
  }
  return clearable;
}

}  // namespace

// Push loops (thesis §3.4): an object pushed since the last grasp that is back where an earlier push
// of it started has gone round a cycle. Forbid the directions it was pushed in from there (until the
// next grasp), so the memoryless planner cannot send it round again.
void Executor::BreakPushLoops() {
  Episode& e = *episode_;
  nlohmann::json loops = nlohmann::json::array();
  for (const auto& o : e.scene.objects)
    for (const Eigen::Vector3d& d : e.loop_guard.Check(o.id, o.centroid_B))
      loops.push_back({{"object", planning::ObjectName(o.id)}, {"direction_m", ToJson(d)}});
  e.loop_breaks = e.loop_guard.breaks();
  if (!loops.empty()) e.sj["push_loops_broken"] = loops;
}

// Symbolic state and plan, first with the predicates as configured, then down the fallback ladder
// (ExecutorConfig::relaxations) while no plan is found. The last rung tried stands: its state,
// problem and plan are left in the episode, its times and unclearable objects in the step.
void Executor::PlanDownTheLadder() {
  Episode& e = *episode_;
  const JointVector q_now = backend_->joints();
  planning::TableClearingProblem problem;
  double predicates_s = 0, planning_s = 0, motion_time_s = 0;
  nlohmann::json unclearable;
  std::size_t rung = 0;
  for (;; ++rung) {
    planning::PredicateConfig rung_config = e.predicate_config;
    if (rung > 0) {
      rung_config.contact_tolerance_m = config_.relaxations[rung - 1].contact_tolerance_m;
      rung_config.grasp_clearance_m = config_.relaxations[rung - 1].grasp_clearance_m;
    }
    auto t0 = Clock::now();
    e.state = std::make_unique<planning::SymbolicState>(planning::ComputeSymbolicState(e.scene, e.gripper, rung_config));
    predicates_s += Since(t0);
    const planning::SymbolicState& state = *e.state;

    problem = planning::ToProblem(state, "step_" + std::to_string(e.step));
    AddForbiddenDirections(state, &problem);

    // Plan with IK backtracking; the oracle builds (and caches) the motion of an action.
    e.motions.clear();
    auto oracle = [&](const pddl::PlanStep& action) {
      const auto t_oracle = Clock::now();
      const planning::Feasibility verdict =
          CheckAction(state, action, q_now, e.grasps, rung_config.geometry.pregrasp_distance_m, &e.motions);
      motion_time_s += Since(t_oracle);
      return verdict;
    };
    t0 = Clock::now();
    e.plan = planning::PlanWithBacktracking(problem, e.domain, e.planner.get(), oracle, e.limits);
    unclearable = nlohmann::json();
    if (e.plan.outcome == planning::BacktrackingOutcome::kNoPlan && e.plan.planner_status == pddl::PlanStatus::kUnsolvable &&
        problem.goal_removed.size() > 1) {
      // Proven: not every object can be cleared, whatever the order (e.g. two too-wide objects that
      // block each other's neighbours). Keep in the goal only the objects that can be removed on
      // their own, and clear those; the others are reported with what blocks them.
      std::vector<std::string> left;
      const std::vector<std::string> clearable = ClearableAlone(problem, e.domain, e.planner.get(), e.limits, &left);
      unclearable = left;
      if (!clearable.empty()) {
        problem.goal_removed = clearable;
        e.plan = planning::PlanWithBacktracking(problem, e.domain, e.planner.get(), oracle, e.limits);
      }
    }
    planning_s += Since(t0);
    const bool found = e.plan.outcome == planning::BacktrackingOutcome::kFeasible && !e.plan.plan.empty();
    if (found || rung == config_.relaxations.size()) break;
  }
  e.problem = problem;
  e.rung = rung;
  AddTime("predicates", "predicates_s", predicates_s, &e.stage_time_s, &e.sj);
  if (rung > 0) {
    e.sj["relaxation"] = {{"rung", rung},
                          {"contact_tolerance_m", config_.relaxations[rung - 1].contact_tolerance_m},
                          {"grasp_clearance_m", config_.relaxations[rung - 1].grasp_clearance_m}};
  }
  if (!unclearable.is_null()) e.sj["unclearable_objects"] = unclearable;
  AddTime("planning", "planning_s", planning_s - motion_time_s, &e.stage_time_s, &e.sj);
  AddTime("motion", "motion_s", motion_time_s, &e.stage_time_s, &e.sj);
}

// Push-loop breaking: the directions forbidden for an object (all of them when pushes are off)
// become ik_unfeasible_dir facts of `problem`.
void Executor::AddForbiddenDirections(const planning::SymbolicState& state,
                                      planning::TableClearingProblem* problem) const {
  for (const auto& so : state.objects) {
    for (int k = 0; k < 4; ++k) {
      const bool forbid =
          config_.push == PushMode::kOff || episode_->loop_guard.Forbidden(so.id, so.geometry.frame.directions_B[k]);
      if (forbid) problem->init.push_back({"ik_unfeasible_dir", {so.name, planning::DirectionNames()[k]}});
    }
  }
}

// The step's record of the decision: facts, geometry, the plan and what backtracking rejected.
void Executor::RecordDecision() {
  Episode& e = *episode_;
  nlohmann::json& sj = e.sj;
  const planning::SymbolicState& state = *e.state;
  const planning::BacktrackingResult& plan = e.plan;
  sj["facts"] = FactsJson(state);
  sj["geometry"] = GeometryJson(state);
  sj["fcl_queries"] = state.stats.fcl_queries;
  e.artifacts.problem_pddl = planning::WriteProblemPddl(plan.problem);
  e.backtracks += static_cast<int>(plan.rejected.size());
  nlohmann::json plan_text = nlohmann::json::array();
  for (const auto& s : plan.plan) plan_text.push_back(s.Text());
  sj["plan"] = plan_text;
  sj["plan_cost"] = plan.cost;
  sj["planner_iterations"] = plan.iterations;
  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& r : plan.rejected) rejected.push_back({{"action", r.action.Text()}, {"reason", r.reason}});
  sj["rejected"] = rejected;
  sj["dropped_objects"] = plan.dropped_objects;
  if (e.step == 0) {
    e.record->first_plan.clear();
    for (const auto& s : plan.plan) e.record->first_plan.push_back(s.Text());
  }
}

// Decide: push-loop breaking -> predicates -> plan -> IK backtracking, down the fallback ladder.
bool Executor::Decide() {
  Episode& e = *episode_;
  EpisodeRecord* record = e.record;
  StepArtifacts& artifacts = e.artifacts;

  BreakPushLoops();
  PlanDownTheLadder();
  const planning::SymbolicState& state = *e.state;
  const planning::BacktrackingResult& plan = e.plan;
  artifacts.state = &state;
  artifacts.relaxation_rung = static_cast<int>(e.rung);
  RecordDecision();
  if (plan.outcome != planning::BacktrackingOutcome::kFeasible || plan.plan.empty()) {
    e.sj["no_plan"] = {{"outcome", planning::ToString(plan.outcome)},
                       {"planner", plan.planner_message},
                       {"objects", NoPlanReasons(state, plan)}};
    record->steps.push_back(e.sj);
    artifacts.chosen_action = "no plan";  // the last images show what is left and what blocks it
    e.outcome = EpisodeOutcome::kNoPlan;
    if (on_step) on_step(*record, artifacts);
    End(EpisodeOutcome::kNoPlan);
    return false;
  }

  e.decision = Decision{};
  e.decision.frame = artifacts.frame;
  e.decision.segmentation = artifacts.segmentation;
  e.decision.scene = &e.scene;
  e.decision.state = &state;
  e.decision.plan = &plan;
  e.decision.relaxation_rung = static_cast<int>(e.rung);
  e.decision.chosen = ActionFromPlanStep(plan.plan.front(), state);
  e.decision.step = &e.sj;
  e.decided = true;
  return true;
}

// Act: execute the action -> execution report -> ground-truth effects -> bookkeeping.
void Executor::Execute(const Action& action, const MotionResult& motion) {
  Episode& e = *episode_;
  EpisodeRecord* record = e.record;
  nlohmann::json& sj = e.sj;
  const std::string text = action.Text();
  const perception::TabletopObject* seen_target = nullptr;
  for (const auto& o : e.scene.objects)
    if (o.id == action.object) seen_target = &o;
  DECLUTTER_DEMAND(seen_target != nullptr, text);
  e.artifacts.chosen_action = text;
  sj["action"] = text;

  const std::vector<TrueObject> before = ground_truth_ ? ground_truth_->Objects() : std::vector<TrueObject>{};
  const ObjectId true_target = ground_truth_ ? NearestTrueObject(before, seen_target->centroid_B) : ObjectId();
  const auto t0 = Clock::now();
  const MotionExecution exec = ExecuteMotion(motion.motion, backend_);
  AddTime("execution", "execution_s", Since(t0), &e.stage_time_s, &sj);
  sj["execution"] = {{"completed", exec.completed}, {"failed_segment", exec.failed_segment},
                     {"message", exec.message}, {"duration_s", exec.duration_s},
                     {"max_tracking_error_rad", exec.max_tracking_error_rad}, {"held_after_close", exec.held_after_close},
                     {"opening_after_close_m", exec.opening_after_close_m}};
  if (!exec.completed) {
    ++e.failed_executions;
    backend_->home();
  }
  record->executed.push_back(text);
  e.relaxed_actions += e.rung > 0;

  const bool is_grasp = action.is_grasp();
  if (is_grasp) {
    ++e.grasps;
    e.loop_guard.NoteGrasp();
  } else {
    ++e.pushes;
  }

  // Ground-truth effects: did the grasp land in the bin, what else moved.
  if (ground_truth_) {
    const std::vector<TrueObject> after = ground_truth_->Objects();
    nlohmann::json disturbed = nlohmann::json::array();
    bool target_in_bin = false;
    for (const auto& t : after)
      if (t.id == true_target) target_in_bin = t.place == ObjectPlace::kInBin;
    for (const Disturbance& d :
         FindDisturbances(before, after, true_target, config_.disturbance_translation_m, config_.disturbance_rotation_rad)) {
      ++e.disturbances;
      e.toppled += d.toppled;
      disturbed.push_back({{"id", d.id.value()}, {"moved_m", d.moved_m}, {"turned_rad", d.turned_rad}, {"toppled", d.toppled}});
    }
    if (is_grasp && !target_in_bin) ++e.failed_grasps;
    sj["true_target"] = true_target.value();
    sj["grasp_succeeded"] = is_grasp ? nlohmann::json(target_in_bin) : nlohmann::json();
    sj["disturbed"] = disturbed;
    sj["truth_after"] = TrueStateJson(after);
  }

  // Tracking and push-loop bookkeeping.
  if (is_grasp) {
    if (exec.held_after_close) e.tracker.NoteRemoved(action.object);
  } else {
    e.tracker.NotePush(action.object, action.length_m * action.direction_B);
    e.loop_guard.NotePush(action.object, seen_target->centroid_B, action.direction_B);
  }
}

// Record: the step joins the record; the action budget.
void Executor::RecordStep() {
  Episode& e = *episode_;
  e.record->steps.push_back(e.sj);
  UpdateMetrics();
  if (on_step) on_step(*e.record, e.artifacts);
}

bool Executor::Observe() {
  if (done()) return false;
  episode_->decided = false;
  try {
    return Sense() && Decide();
  } catch (const BackendFailure& failure) {
    EndWithBackendFailure(failure);
    return false;
  }
}

bool Executor::Act(const std::optional<Action>& override_action) {
  if (done()) return false;
  Episode& e = *episode_;
  if (!e.decided) throw Error("executor: Act() without a decision (call Observe() first)");
  const planning::SymbolicState& state = *e.state;
  Action action = e.decision.chosen;
  const MotionResult* motion = nullptr;
  MotionResult caller_motion;
  if (!override_action) {
    motion = &e.motions.at(action.Text());
  } else {
    // The caller's action: an object of this step's state, a push direction of it, and a motion
    // that passes the same IK check as the planner's actions. Nothing changes if it does not.
    action = *override_action;
    const planning::SymbolicObject* object = state.FindObject(planning::ObjectName(action.object));
    if (!object) {
      std::string names;
      for (const auto& so : state.objects) names += " " + so.name;
      throw BadInput("action " + action.Text() + ": no object " + planning::ObjectName(action.object) +
                     " in this step's state (objects:" + names + ")");
    }
    if (!action.is_grasp()) {
      if (action.direction < 0 || action.direction >= 4)
        throw BadInput("action " + action.Text() + ": direction must be 0..3, got " + std::to_string(action.direction));
      if (!(action.length_m >= 0) || !std::isfinite(action.length_m))
        throw BadInput("action " + action.Text() + ": length_m must be >= 0 (0: the planner's length)");
      const planning::PushGeometry& p = object->geometry.push[action.direction];
      action.direction_B = p.direction_B;
      if (action.length_m == 0) action.length_m = p.length_m;
    }
    const pddl::PlanStep step = action.ToPlanStep();
    const double planned_length =
        action.is_grasp() ? 0.0 : object->geometry.push[action.direction].length_m;
    const auto cached = e.motions.find(step.Text());
    if (cached != e.motions.end() && action.length_m == planned_length) {
      caller_motion = cached->second;
    } else {
      std::map<std::string, MotionResult> motions;
      planning::PredicateConfig rung_config = e.predicate_config;
      const planning::Feasibility verdict =
          CheckAction(state, step, backend_->joints(), e.grasps, rung_config.geometry.pregrasp_distance_m, &motions,
                      action.is_grasp() ? 0.0 : action.length_m);
      if (!motions.count(step.Text()))
        throw BadInput("action " + step.Text() + ": infeasible: " + verdict.reason);
      caller_motion = motions[step.Text()];
    }
    if (!caller_motion.ok())
      throw BadInput("action " + step.Text() + ": infeasible: " + caller_motion.segment + ": " + caller_motion.reason);
    motion = &caller_motion;
    e.sj["action_source"] = "caller";
  }
  e.decided = false;
  try {
    Execute(action, *motion);
    RecordStep();
  } catch (const BackendFailure& failure) {
    EndWithBackendFailure(failure);
  }
  return !done();
}

bool Executor::Step(const std::optional<Action>& action) { return Observe() && Act(action); }

EpisodeOutcome Executor::Run(EpisodeRecord* record) {
  // Every step either executes one action or ends the episode; the action budget bounds the loop.
  if (Begin(record))
    while (Observe() && Act()) {
    }
  return outcome();
}

std::vector<Action> Executor::LegalActions() const {
  std::vector<Action> legal;
  if (!decision()) return legal;
  const Episode& e = *episode_;
  const pddl::PddlDomain domain = pddl::ParseDomain(e.domain, "table_clearing.pddl");
  const pddl::PddlProblem problem = pddl::ParseProblem(planning::WriteProblemPddl(e.problem), "problem", domain);
  const pddl::GroundTask task = pddl::Ground(domain, problem);
  const std::set<int> init(task.init.begin(), task.init.end());
  for (std::size_t i = 0; i < task.operators.size(); ++i) {
    const pddl::GroundOperator& op = task.operators[i];
    bool holds = true;
    for (int a : op.pre.pos) holds = holds && init.count(a) > 0;
    for (int a : op.pre.neg) holds = holds && init.count(a) == 0;
    if (!holds) continue;
    pddl::PlanStep step;
    step.action = task.action_names[op.action];
    for (int arg : op.args) step.args.push_back(task.object_names[arg]);
    legal.push_back(ActionFromPlanStep(step, *e.state));
  }
  std::sort(legal.begin(), legal.end(), [](const Action& a, const Action& b) { return a.Text() < b.Text(); });
  return legal;
}

}  // namespace declutter::control
