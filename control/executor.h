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
#include <string>
#include <vector>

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

namespace declutter {
class JsonReader;
}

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
struct Relaxation {
  double contact_tolerance_m = 0.015;  ///< replaces PredicateConfig::contact_tolerance_m
  double grasp_clearance_m = 0.0;      ///< replaces PredicateConfig::grasp_clearance_m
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

/// Configuration of an episode: every component's config plus the executor's own stop rules.
struct ExecutorConfig {
  PerceptionMode perception = PerceptionMode::kDepth;  ///< JSON "perception": "depth" | "ground-truth"
  PushMode push = PushMode::kUntilGraspable;           ///< JSON "push": "until-graspable" | "fixed" | "off"
  std::string planner = "builtin";                     ///< "builtin" | "fast-downward"
  std::string search = "astar";                        ///< built-in search: "astar" | "gbfs" | "anytime"
  double planner_time_limit_s = 10.0;                  ///< per planner call
  std::string fast_downward_path;                      ///< fast-downward.py (empty: PATH / DECLUTTER_FAST_DOWNWARD)
  int max_actions = 0;                                 ///< action budget; 0 = 3 x objects perceived at the first frame + 5
  double wall_time_budget_s = 900.0;                   ///< stop after this much wall time
  double sim_time_budget_s = 3600.0;                   ///< stop after this much backend (simulated) time
  int max_state_repeats = 3;                           ///< stop when the same object layout is seen this often
  double loop_return_distance_m = 0.03;                ///< push loop: the object came back within this of an earlier pose
  double disturbance_translation_m = 0.02;             ///< a non-target object moved farther than this is disturbed
  double disturbance_rotation_rad = 0.2617993877991494;///< ... or turned more than this (15 deg)
  perception::SegmentationConfig segmentation;         ///< JSON "segmentation"
  /// JSON "predicates" (with its "geometry"). The executor's default differs from the thesis' in one
  /// value, the grasp clearance: 1 cm instead of 2 cm (see ExecutorPredicateDefaults).
  planning::PredicateConfig predicates = ExecutorPredicateDefaults();
  MotionConfig motion;                                 ///< JSON "motion"
  /// JSON "relaxations": [{"contact_tolerance_m": .., "grasp_clearance_m": ..}, ...]; [] = plan
  /// with the predicates as configured only (the thesis' behaviour).
  std::vector<Relaxation> relaxations = {{0.015, 0.0}, {0.03, 0.0}};
  nlohmann::json source_json = nlohmann::json::object();  ///< the JSON this config was read from

  /// Throws BadInput naming the bad field.
  void Validate() const;
  /// Reads the fields present (unknown ones rejected), then validates.
  static ExecutorConfig FromJson(const nlohmann::json& json, const std::string& source);
  /// Every field, as FromJson reads them (stored with its hash in each episode record).
  nlohmann::json ToJson() const;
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

/// Runs episodes on one backend.
class Executor {
 public:
  /// `ground_truth` may be null (a real robot). `world` gives the bin and home poses.
  Executor(Backend* backend, const GroundTruth* ground_truth, const Kinematics* kinematics, WorldSpec world,
           ExecutorConfig config);

  /// Called after every step with the record so far and the step's artifacts.
  std::function<void(const EpisodeRecord&, const StepArtifacts&)> on_step;

  /// Runs one episode to its end and returns its outcome; `*record` holds everything.
  EpisodeOutcome Run(EpisodeRecord* record);

 private:
  /// The IK backtracking's oracle (thesis Algorithm 1): builds the motion of `action` in `state`
  /// from `q_now` (a grasp also turned by 180 deg, the fingers being interchangeable), stores it in
  /// `*motions` under the action's text and says whether it is feasible. `drops` is the number of
  /// grasps so far (which bin quadrant the drop goes to).
  planning::Feasibility CheckAction(const planning::SymbolicState& state, const pddl::PlanStep& action,
                                    const JointVector& q_now, int drops, double pregrasp_distance_m,
                                    std::map<std::string, MotionResult>* motions) const;

  Backend* backend_;
  const GroundTruth* ground_truth_;
  const Kinematics* kinematics_;
  WorldSpec world_;
  ExecutorConfig config_;
};

}  // namespace declutter::control
