#pragma once
/// @file
/// The closed loop of the thesis (Algorithm 1 plus replanning, docs/architecture.md): sense -> segment ->
/// predicates -> plan -> IK backtracking -> execute the first action -> sense again, until the table
/// is clear or a stop rule fires. The executor drives any control::Backend; an optional GroundTruth
/// (the simulator's) feeds the metrics and the `ground-truth` perception mode.
///
/// Every step is appended to an EpisodeRecord, which the caller may persist after each step (the
/// `on_step` callback), so a crash mid-episode leaves the record written so far readable.

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "common/world_spec.h"
#include "control/backend.h"
#include "control/ground_truth.h"
#include "control/kinematics.h"
#include "control/motion.h"
#include "perception/tabletop.h"
#include "planning/backtracking.h"
#include "planning/object_geometry.h"
#include "planning/predicates.h"
#include "planning/symbolic_state.h"

namespace declutter::control {

/// The predicate parameters the executor runs with unless configured: the thesis' values
/// (planning::PredicateConfig) except grasp_clearance_m = 0.01. The thesis kept 2 cm between the
/// open fingers and any neighbour, a margin for Kinect footprints about 1 cm too wide; ours are
/// within a few millimetres of the truth (perception's footprint bench), and in the generator's
/// clutter (neighbours 0-3 cm apart) 2 cm blocked most grasps: over the same 16 scenes (seeds 0-15)
/// 68% of the objects were removed with 2 cm, 85% with 1 cm, at 0.05 disturbances per action.
inline planning::PredicateConfig ExecutorPredicateDefaults() {
  planning::PredicateConfig c;
  c.grasp_clearance_m = 0.01;
  return c;
}

/// One rung of the executor's fallback ladder. Where no plan exists under the predicates as
/// configured (a dense cluster: every grasp has a neighbour within the grasp clearance, every push
/// would brush one), the executor recomputes the symbolic state with these tolerances and plans
/// again, rung after rung, before it gives up: a careful person first looks for an action that
/// touches nothing, then for one that touches a neighbour least. Each rung must be at least as
/// permissive as the one before. The predicates' collisions at the grasp pose and at the push start
/// (and on its descent) are never relaxed; only how close a grasp may come to a neighbour and how
/// much deeper a push may drive into one than it already is.
#define DECLUTTER_RELAXATION_FIELDS(FIELD)                                                                             \
  FIELD(double, contact_tolerance_m, 0.015, NonNegative().Required(),                                                  \
        "replaces PredicateConfig::contact_tolerance_m (>= the rung before)")                                          \
  FIELD(double, grasp_clearance_m, 0.0, NonNegative().Required(),                                                      \
        "replaces PredicateConfig::grasp_clearance_m (<= the rung before)")
struct Relaxation {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_RELAXATION_FIELDS)
};

/// How pushes are used (issue 8, the thesis' planned experiments).
enum class PushMode {
  kUntilGraspable,  ///< push length: until the object's grasp is clear (the thesis' final rule)
  kFixed,           ///< push length: a multiple of the object's extent along the push
  kOff,             ///< grasp only: push actions are never planned
};
/// Where the executor's objects come from.
enum class PerceptionMode {
  kDepth,        ///< segment the backend's depth frame (the real loop)
  kGroundTruth,  ///< the simulator's true object shapes (separates perception from planning errors)
};
/// The modes' names in configs and on the command line.
inline const EnumNames<PushMode>& ConfigEnumNames(PushMode) {
  static const EnumNames<PushMode> k = {
      {PushMode::kUntilGraspable, "until-graspable"}, {PushMode::kFixed, "fixed"}, {PushMode::kOff, "off"}};
  return k;
}
inline const EnumNames<PerceptionMode>& ConfigEnumNames(PerceptionMode) {
  static const EnumNames<PerceptionMode> k = {{PerceptionMode::kDepth, "depth"},
                                              {PerceptionMode::kGroundTruth, "ground-truth"}};
  return k;
}

/// The fields of ExecutorConfig (common/config_fields.h).
#define DECLUTTER_EXECUTOR_CONFIG_FIELDS(FIELD)                                                                        \
  FIELD(PerceptionMode, perception, PerceptionMode::kDepth, Any(), "where the objects come from")                     \
  FIELD(PushMode, push, PushMode::kUntilGraspable, Any(), "how pushes are used (off: grasp only)")                    \
  FIELD(std::string, planner, "builtin", OneOf("builtin", "fast-downward"), "the PDDL planner")                       \
  FIELD(std::string, search, "astar", OneOf("astar", "gbfs", "anytime"), "the built-in planner's search")             \
  FIELD(double, planner_time_limit_s, 10.0, Positive(), "per planner call")                                           \
  FIELD(std::string, fast_downward_path, "", Any(), "fast-downward.py (empty: PATH / DECLUTTER_FAST_DOWNWARD)")       \
  FIELD(int, max_actions, 0, NonNegative(), "action budget; 0 = 3 x objects perceived at the first frame + 5")        \
  FIELD(double, wall_time_budget_s, 900.0, Positive(), "stop after this much wall time")                              \
  FIELD(double, sim_time_budget_s, 3600.0, Positive(), "stop after this much backend (simulated) time")               \
  FIELD(int, max_state_repeats, 3, AtLeast(1), "stop when the same object layout is seen this often")                 \
  FIELD(double, loop_return_distance_m, 0.03, Positive(), "push loop: the object came back within this of an earlier pose") \
  FIELD(double, disturbance_translation_m, 0.02, Positive(), "a non-target object moved farther than this is disturbed") \
  FIELD(double, disturbance_rotation_rad, 0.2617993877991494, Positive(), "... or turned more than this (15 deg)")     \
  FIELD(perception::SegmentationConfig, segmentation, {}, Any(), "the tabletop pipeline")                             \
  /* The executor's default differs from the thesis' in one value, the grasp clearance: 1 cm instead of                \
     2 cm (see ExecutorPredicateDefaults). */                                                                          \
  FIELD(planning::PredicateConfig, predicates, ExecutorPredicateDefaults(), Any(), "the predicates and push costs")    \
  FIELD(MotionConfig, motion, {}, Any(), "the grasp and push motions")                                                \
  /* [] = plan with the predicates as configured only (the thesis' behaviour). */                                     \
  FIELD(std::vector<Relaxation>, relaxations, (std::vector<Relaxation>{{0.015, 0.0}, {0.03, 0.0}}), Any(),            \
        "the fallback ladder's rungs, tried in order where no plan exists")

/// Configuration of an episode: every component's config plus the executor's own stop rules.
struct ExecutorConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_EXECUTOR_CONFIG_FIELDS)
  /// Each rung of the ladder at least as permissive as the one before (the first: than the predicates).
  static void CheckRelations(const ExecutorConfig& c, const ConfigPath& where);
};

const char* ToString(PushMode mode);
const char* ToString(PerceptionMode mode);

/// Why an episode ended.
enum class EpisodeOutcome {
  kCleared,         ///< the table is clear (perception sees no object, and the ground truth, where there is one, agrees)
  kMissedObjects,   ///< perception sees an empty table but the ground truth has objects left on it (missed, merged into the table)
  kNoPlan,          ///< objects remain but no feasible plan exists (reasons recorded)
  kActionBudget,    ///< the action budget ran out
  kRepeatedState,   ///< the same layout came back too often
  kWallTimeBudget,  ///< the wall-time budget ran out
  kSimTimeBudget,   ///< the simulated-time budget ran out
  kPerceptionFailed,///< the frame could not be segmented (no table in view, ...)
  kBackendFailure,  ///< the backend failed (connection lost, physics blow-up)
};
const char* ToString(EpisodeOutcome outcome);

/// Persistent record of an episode so far (written as episode.json).
struct EpisodeRecord {
  nlohmann::json header;                 ///< config + hash, scene, seed, build revision (set by the caller)
  std::vector<nlohmann::json> steps;     ///< one object per step
  nlohmann::json metrics = nlohmann::json::object();  ///< metrics so far
  std::string outcome = "running";       ///< ToString(EpisodeOutcome) once finished
  std::vector<std::string> executed;     ///< executed actions, e.g. "(push o3 dir1)"
  std::vector<std::string> first_plan;   ///< the first step's plan
  /// The whole record as JSON.
  nlohmann::json ToJson() const;
};

/// Optional per-step outputs for images (left empty unless asked for).
struct StepArtifacts {
  const perception::DepthFrame* frame = nullptr;       ///< the frame sensed this step (null if none was taken)
  const perception::SegmentationResult* segmentation = nullptr;  ///< its segmentation (null in ground-truth mode)
  const perception::TabletopScene* scene = nullptr;    ///< the objects of this step
  const planning::SymbolicState* state = nullptr;      ///< the symbolic state
  std::string chosen_action;                           ///< the executed action ("" if none)
  int relaxation_rung = 0;                             ///< the rung of the fallback ladder it was planned on (0: none)
  std::string problem_pddl;                            ///< the PDDL problem of this step
};

/// An action crossing the planner/executor boundary, as a typed value (the record keeps its PDDL
/// text, Text()). Objects are named by their id in the step's state: the tracked id with depth
/// perception, the scene id with ground truth (planning::ObjectName gives "o<id>").
struct Action {
  enum class Type { kGrasp, kPush };
  Type type = Type::kGrasp;
  ObjectId object;              ///< the object grasped or pushed
  int direction = -1;           ///< push: which of the object's four push directions (planning::DirectionNames)
  /// Push: unit direction in B and length [m], filled from the state the action was planned in. A
  /// caller's override may give length_m > 0 to push farther or shorter than the planner's length.
  Eigen::Vector3d direction_B = Eigen::Vector3d::Zero();
  double length_m = 0.0;

  static Action Grasp(ObjectId object);
  static Action Push(ObjectId object, int direction, double length_m = 0.0);
  bool is_grasp() const { return type == Type::kGrasp; }
  /// The PDDL text, e.g. "(grasp o3)", "(push o3 dir1)".
  std::string Text() const;
  /// The PDDL plan step.
  pddl::PlanStep ToPlanStep() const;
};

/// The typed action of plan step `step` in `state` (a push's direction and length from the object's
/// geometry). Throws BadInput naming the step for an unknown action, object or direction.
Action ActionFromPlanStep(const pddl::PlanStep& step, const planning::SymbolicState& state);

/// What the sense and decide phases of the current step produced (valid from Observe() returning
/// true until the next Act()).
struct Decision {
  const perception::DepthFrame* frame = nullptr;  ///< the frame sensed (null in ground-truth mode without on_step)
  const perception::SegmentationResult* segmentation = nullptr;  ///< its segmentation (null in ground-truth mode)
  const perception::TabletopScene* scene = nullptr;  ///< the tracked objects
  const planning::SymbolicState* state = nullptr;    ///< the symbolic state on the rung that stood
  const planning::BacktrackingResult* plan = nullptr;///< the plan after IK backtracking (feasible, non-empty)
  int relaxation_rung = 0;                           ///< the fallback ladder's rung (0: the predicates as configured)
  Action chosen;                                     ///< the declutter policy's choice: the plan's first action
  const nlohmann::json* step = nullptr;              ///< the step's record so far
};

/// Runs episodes on one backend. An episode is a loop over named phases that every caller shares:
///
///     Begin(record);                     // start counts, arm home
///     while (Observe() && Act()) {}      // Observe = sense + decide; Act = act + record
///
/// Run() is exactly that loop. An outside caller (the Python module) steps it the same way and may
/// pass its own action to Act(); whatever it does, the stop rules, budgets and record are the same.
/// Sense: frame -> segmentation -> tracked objects (or the ground truth's objects); ends the
/// episode on budgets, an empty table, a perception failure or a repeated layout. Decide: push-loop
/// breaking -> predicates -> plan -> IK backtracking, down the fallback ladder; ends it when no
/// plan exists. Act: execute -> execution report -> ground-truth effects -> tracker and loop guard
/// bookkeeping -> record; ends it on the action budget. A BackendFailure in any phase ends it with
/// outcome backend_failure, the record kept.
class Executor {
 public:
  /// `ground_truth` may be null (a real robot). `world` gives the bin and home poses.
  Executor(Backend* backend, const GroundTruth* ground_truth, const Kinematics* kinematics, WorldSpec world,
           ExecutorConfig config);
  ~Executor();

  /// Called after every step with the record so far and the step's artifacts.
  std::function<void(const EpisodeRecord&, const StepArtifacts&)> on_step;

  /// Runs one episode to its end and returns its outcome; `*record` holds everything.
  EpisodeOutcome Run(EpisodeRecord* record);

  /// Starts an episode recorded in `*record` (which must outlive it): the start counts, the arm
  /// home. False if the episode already ended (home not reached: backend_failure).
  bool Begin(EpisodeRecord* record);
  /// Sense and decide for the next step. True when an action is ready (decision()); false when
  /// the episode ended (outcome()).
  bool Observe();
  /// Executes `action` (default: the decision's chosen action) and records the step. True while
  /// the episode goes on. A caller's action must name an object of the state and, for a push, one
  /// of its directions, and must pass the IK check; else BadInput is thrown and nothing changes
  /// (the same decision stands). Such a step is recorded with "action_source": "caller".
  bool Act(const std::optional<Action>& action = std::nullopt);
  /// One whole step: Observe() and, if an action is ready, Act(action). True while the episode goes on.
  bool Step(const std::optional<Action>& action = std::nullopt);

  /// The current step's decision (Observe() returned true and Act() has not run yet), else null.
  const Decision* decision() const;
  /// The actions whose PDDL preconditions hold in the current decision's problem (the push-loop
  /// breaking's forbidden directions included), unchecked by IK; empty without a decision.
  std::vector<Action> LegalActions() const;
  /// What the current step sensed and decided so far (frame, segmentation, scene, state): valid
  /// from Observe() until the next Observe(), also when Observe() ended the episode (empty where
  /// it ended before sensing).
  const StepArtifacts& current_artifacts() const;
  /// The current step's record so far (null JSON before the first Observe()).
  const nlohmann::json& current_step() const;
  /// True once the episode has ended (or before Begin()).
  bool done() const;
  /// The outcome (kActionBudget's "running" placeholder until done()).
  EpisodeOutcome outcome() const;
  const ExecutorConfig& config() const { return config_; }

 private:
  struct Episode;
  /// The IK backtracking's oracle (thesis Algorithm 1): builds the motion of `action` in `state`
  /// from `q_now` (a grasp also turned by 180 deg, the fingers being interchangeable), stores it in
  /// `*motions` under the action's text and says whether it is feasible. `drops` is the number of
  /// grasps so far (which bin quadrant the drop goes to). `push_length_m` > 0 replaces the state's
  /// push length.
  planning::Feasibility CheckAction(const planning::SymbolicState& state, const pddl::PlanStep& action,
                                    const JointVector& q_now, int drops, double pregrasp_distance_m,
                                    std::map<std::string, MotionResult>* motions, double push_length_m = 0) const;
  bool Sense();
  bool SenseAndSegment();  // Sense()'s first stage
  bool Decide();
  // Decide()'s stages, in order.
  void BreakPushLoops();
  void PlanDownTheLadder();
  void AddForbiddenDirections(const planning::SymbolicState& state, planning::TableClearingProblem* problem) const;
  void RecordDecision();
  void Execute(const Action& action, const MotionResult& motion);
  void RecordStep();
  void End(EpisodeOutcome outcome, const std::string& error = "");
  void EndWithBackendFailure(const BackendFailure& e);
  void UpdateMetrics();

  Backend* backend_;
  const GroundTruth* ground_truth_;
  const Kinematics* kinematics_;
  WorldSpec world_;
  ExecutorConfig config_;
  std::unique_ptr<Episode> episode_;
};

}  // namespace declutter::control
