// The executor driven directly (issue 18): a scripted robot written for the test stands in for the
// backend. Its table is a list of states (sim::Scene objects, which of them are in the bin, which a
// camera would miss); an action's effect shows when the arm comes back home at its end, and the
// execution reports follow a script (a failed trajectory, a BackendFailure). Everything else is real:
// ground-truth tabletop scenes, predicates, the planner, IK backtracking and the motions, and in the
// depth tests frames rendered once by the synthetic Kinect and segmented by PCL.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>

#include "common/error.h"
#include "common/gripper_dimensions.h"
#include "common/paths.h"
#include "common/world_spec.h"
#include "control/executor.h"
#include "control/motion.h"
#include "planning/symbolic_state.h"
#include "sim/ground_truth.h"
#include "sim/kinect.h"
#include "sim/scene_io.h"
#include "sim/world.h"

using namespace declutter;
using namespace declutter::control;

namespace {

// One state of the scripted table.
struct TableState {
  std::vector<sim::SceneObject> objects;  // every object of the episode, in scene order
  std::set<int> in_bin;                   // ids in the bin
  std::set<int> unseen;                   // ids on the table that the tabletop view leaves out
};

class ScriptedRobot : public Backend, public GroundTruth {
 public:
  explicit ScriptedRobot(std::vector<TableState> states, std::vector<perception::DepthFrame> frames = {})
      : states_(std::move(states)), frames_(std::move(frames)), q_(HomeJoints(DefaultWorldSpec())) {}

  // The script of execution reports: the n-th call of execute() (1-based) fails or throws.
  int fail_execute_call = 0;
  int throw_execute_call = 0;
  bool home_reachable = true;
  bool throw_on_sense = false;

  // What happened.
  int execute_calls = 0;
  int home_calls = 0;
  int senses = 0;
  std::size_t index() const { return index_; }

  perception::DepthFrame sense() override {
    if (throw_on_sense) throw BackendFailure("scripted: camera gone");
    ++senses;
    if (frames_.empty()) return perception::DepthFrame();
    return frames_[std::min(index_, frames_.size() - 1)];
  }
  JointVector joints() override { return q_; }
  ExecutionReport execute(const JointTrajectory& trajectory) override {
    ++execute_calls;
    if (execute_calls == throw_execute_call) throw BackendFailure("scripted: physics blew up");
    ExecutionReport r;
    r.duration_s = trajectory.duration_s();
    time_s_ += r.duration_s;
    if (execute_calls == fail_execute_call) {
      r.reached = false;
      r.message = "scripted: stopped short";
      return r;
    }
    r.reached = true;
    q_ = trajectory.position.back();
    // The arm back home at the end of an action: its effect shows.
    if ((q_ - HomeJoints(DefaultWorldSpec())).cwiseAbs().maxCoeff() < 1e-9) index_ = std::min(index_ + 1, states_.size() - 1);
    return r;
  }
  GripperReport gripper(GripperCommand command) override {
    GripperReport g;
    g.holding = command == GripperCommand::kClose;
    g.opening_m = g.holding ? 0.04 : 0.07;
    return g;
  }
  ExecutionReport home() override {
    ++home_calls;
    ExecutionReport r;
    r.reached = home_reachable;
    if (!home_reachable) r.message = "scripted: joint 4 stuck";
    if (home_reachable) q_ = HomeJoints(DefaultWorldSpec());
    return r;
  }

  std::vector<TrueObject> Objects() const override {
    std::vector<TrueObject> out;
    const TableState& s = states_[index_];
    for (const auto& o : s.objects) {
      TrueObject t;
      t.id = o.id;
      t.X_BO = o.X_BO();
      t.place = s.in_bin.count(o.id.value()) ? ObjectPlace::kInBin : ObjectPlace::kOnTable;
      out.push_back(t);
    }
    return out;
  }
  perception::TabletopScene Tabletop() const override {
    const TableState& s = states_[index_];
    sim::Scene scene;
    scene.world = DefaultWorldSpec();
    for (const auto& o : s.objects)
      if (!s.in_bin.count(o.id.value()) && !s.unseen.count(o.id.value())) scene.objects.push_back(o);
    return sim::GroundTruthTabletopScene(scene);
  }
  double sim_time_s() const override { return time_s_; }

 private:
  std::vector<TableState> states_;
  std::vector<perception::DepthFrame> frames_;
  std::size_t index_ = 0;
  JointVector q_;
  double time_s_ = 0;
};

sim::SceneObject Box(int id, double x, double y, Eigen::Vector3d size) {
  sim::SceneObject o;
  o.id = ObjectId(id);
  o.shape = sim::ShapeType::kBox;
  o.size_m = size;
  o.position_m = Eigen::Vector3d(x, y, 0.5 * size.z());
  return o;
}

// 4 cm across (the closing axis, x), 9 cm long (wider than the 7 cm opening: closed across x only).
const Eigen::Vector3d kLong(0.04, 0.09, 0.05);
const Eigen::Vector3d kCube(0.05, 0.05, 0.05);

ExecutorConfig GroundTruthConfig() {
  ExecutorConfig c;
  c.perception = PerceptionMode::kGroundTruth;
  return c;
}

struct Run {
  EpisodeRecord record;
  EpisodeOutcome outcome;
  int final_callbacks = 0;  // on_step calls with the final record (no artifacts)
};

Run RunEpisode(ScriptedRobot* robot, const ExecutorConfig& config, bool with_truth = true) {
  static const Kinematics kinematics;
  Executor executor(robot, with_truth ? robot : nullptr, &kinematics, DefaultWorldSpec(), config);
  Run run;
  executor.on_step = [&](const EpisodeRecord& r, const StepArtifacts& a) {
    if (!a.scene && r.outcome != "running") ++run.final_callbacks;
  };
  run.outcome = executor.Run(&run.record);
  return run;
}

}  // namespace

TEST_CASE("Executor: two separate boxes are grasped one by one and the table is cleared", "[control][executor]") {
  const std::vector<sim::SceneObject> objects = {Box(0, 0.50, -0.10, kCube), Box(1, 0.55, 0.12, kCube)};
  ScriptedRobot robot({{objects, {}, {}}, {objects, {0}, {}}, {objects, {0, 1}, {}}});
  const Run run = RunEpisode(&robot, GroundTruthConfig());
  CHECK(run.outcome == EpisodeOutcome::kCleared);
  CHECK(run.record.outcome == "cleared");
  REQUIRE(run.record.executed.size() == 2);
  CHECK(run.record.executed[0].rfind("(grasp ", 0) == 0);
  CHECK(run.record.executed[0] != run.record.executed[1]);
  REQUIRE(run.record.steps.size() == 3);
  CHECK(run.record.steps[2]["objects"].empty());
  CHECK(run.record.first_plan.size() == 2);
  const auto& m = run.record.metrics;
  CHECK(m["grasps"] == 2);
  CHECK(m["pushes"] == 0);
  CHECK(m["removed"] == 2);
  CHECK(m["objects_start"] == 2);
  CHECK(m["perceived_start"] == 2);
  CHECK(m["failed_grasps"] == 0);
  CHECK(m["plan_edit_distance"] == 0);
  CHECK(m["sim_time_s"].get<double>() > 0);
  CHECK(run.final_callbacks == 1);
}

TEST_CASE("Executor: an empty view with objects left on the true table ends as missed_objects", "[control][executor]") {
  const std::vector<sim::SceneObject> objects = {Box(0, 0.50, -0.10, kCube), Box(1, 0.55, 0.12, kCube)};
  ScriptedRobot robot({{objects, {}, {1}}, {objects, {0}, {1}}});
  const Run run = RunEpisode(&robot, GroundTruthConfig());
  CHECK(run.outcome == EpisodeOutcome::kMissedObjects);
  CHECK(run.record.executed.size() == 1);
  REQUIRE(run.record.steps.size() == 2);
  CHECK(run.record.steps[1]["missed_objects"] == nlohmann::json::array({1}));
  CHECK(run.record.metrics["perceived_start"] == 1);
  CHECK(run.record.metrics["objects_start"] == 2);
}

TEST_CASE("Executor: stop rules — action budget, perceived-count budget, repeated layout", "[control][executor]") {
  const std::vector<sim::SceneObject> two = {Box(0, 0.50, -0.10, kCube), Box(1, 0.55, 0.12, kCube)};
  SECTION("max_actions 1: one action, then action_budget") {
    ScriptedRobot robot({{two, {}, {}}, {two, {0}, {}}});
    ExecutorConfig c = GroundTruthConfig();
    c.max_actions = 1;
    const Run run = RunEpisode(&robot, c);
    CHECK(run.outcome == EpisodeOutcome::kActionBudget);
    CHECK(run.record.executed.size() == 1);
    // The budget is checked on the next frame, which is recorded with what it saw.
    REQUIRE(run.record.steps.size() == 2);
    CHECK(run.record.steps[1]["objects"].size() == 1);
    CHECK_FALSE(run.record.steps[1].contains("action"));
  }
  const std::vector<sim::SceneObject> one = {Box(0, 0.52, 0.0, kCube)};
  SECTION("max_actions 1 and one object: the action that clears the table ends cleared") {
    ScriptedRobot robot({{one, {}, {}}, {one, {0}, {}}});
    ExecutorConfig c = GroundTruthConfig();
    c.max_actions = 1;
    const Run run = RunEpisode(&robot, c);
    CHECK(run.outcome == EpisodeOutcome::kCleared);
    CHECK(run.record.executed.size() == 1);
  }
  SECTION("a grasp that never removes the box: the layout repeats") {
    ScriptedRobot robot({{one, {}, {}}});
    const Run run = RunEpisode(&robot, GroundTruthConfig());
    CHECK(run.outcome == EpisodeOutcome::kRepeatedState);
    // Seen 4 times (max_state_repeats 3), grasped after each of the first 3 sightings.
    CHECK(run.record.steps.size() == 4);
    CHECK(run.record.executed.size() == 3);
    CHECK(run.record.metrics["failed_grasps"] == 3);
  }
  SECTION("without the repeat rule the default budget is 3 x perceived + 5") {
    ScriptedRobot robot({{one, {}, {}}});
    ExecutorConfig c = GroundTruthConfig();
    c.max_state_repeats = 100;
    const Run run = RunEpisode(&robot, c);
    CHECK(run.outcome == EpisodeOutcome::kActionBudget);
    CHECK(run.record.executed.size() == 3 * 1 + 5);
  }
}

TEST_CASE("Executor: wall-time and simulated-time budgets", "[control][executor]") {
  const std::vector<sim::SceneObject> two = {Box(0, 0.50, -0.10, kCube), Box(1, 0.55, 0.12, kCube)};
  SECTION("wall time") {
    ScriptedRobot robot({{two, {}, {}}});
    ExecutorConfig c = GroundTruthConfig();
    c.wall_time_budget_s = 1e-9;
    const Run run = RunEpisode(&robot, c);
    CHECK(run.outcome == EpisodeOutcome::kWallTimeBudget);
    CHECK(run.record.steps.empty());
    CHECK(run.final_callbacks == 1);
  }
  SECTION("simulated time: the first action's trajectories take longer than the budget") {
    ScriptedRobot robot({{two, {}, {}}, {two, {0}, {}}});
    ExecutorConfig c = GroundTruthConfig();
    c.sim_time_budget_s = 0.5;
    const Run run = RunEpisode(&robot, c);
    CHECK(run.outcome == EpisodeOutcome::kSimTimeBudget);
    CHECK(run.record.executed.size() == 1);
    CHECK(run.record.metrics["sim_time_s"].get<double>() > 0.5);
  }
}

TEST_CASE("Executor: IK backtracking rejects the unreachable box and grasps the reachable one", "[control][executor]") {
  // scenes/unreachable.json: box 1 at x = 0.98 m is beyond the arm's reach.
  const std::vector<sim::SceneObject> objects = {Box(0, 0.55, 0.10, {0.06, 0.06, 0.06}), Box(1, 0.98, -0.30, {0.06, 0.06, 0.06})};
  ScriptedRobot robot({{objects, {}, {}}, {objects, {0}, {}}});
  const Run run = RunEpisode(&robot, GroundTruthConfig());
  CHECK(run.outcome == EpisodeOutcome::kNoPlan);
  REQUIRE(run.record.executed.size() == 1);
  CHECK(run.record.executed[0] == "(grasp o0)");
  REQUIRE(run.record.steps.size() == 2);
  // Only the first action is checked: o0's grasp passes at step 0; at step 1 every action on o1
  // fails the IK check and o1 leaves the goal.
  CHECK(run.record.steps[0]["rejected"].empty());
  const auto& second = run.record.steps[1];
  bool rejected_o1 = false;
  for (const auto& r : second["rejected"]) rejected_o1 = rejected_o1 || r["action"].get<std::string>().find("o1") != std::string::npos;
  CHECK(rejected_o1);
  CHECK(second["dropped_objects"] == nlohmann::json::array({"o1"}));
  CHECK(run.record.metrics["backtracks"].get<int>() >= 2);
  // The last step says why o1 stays.
  const auto& why = run.record.steps[1]["no_plan"]["objects"];
  REQUIRE(why.size() == 1);
  CHECK(why[0]["object"] == "o1");
  CHECK(why[0]["unreachable"] == "every action infeasible");
}

TEST_CASE("Executor: the fallback ladder grasps where the configured clearance leaves no plan", "[control][executor]") {
  // Two long boxes with 5 cm between their faces along the closing axis: each open finger comes
  // within 1 cm of the other box (blocked at the configured 1 cm clearance), not within 0 cm. Grasp
  // only, so no push can part them.
  const std::vector<sim::SceneObject> objects = {Box(0, 0.50, 0.0, kLong), Box(1, 0.50 + 0.04 + 0.05, 0.0, kLong)};
  ExecutorConfig c = GroundTruthConfig();
  c.push = PushMode::kOff;
  SECTION("with the ladder: rung 1, counted and recorded") {
    ScriptedRobot robot({{objects, {}, {}}, {objects, {0}, {}}, {objects, {0, 1}, {}}});
    const Run run = RunEpisode(&robot, c);
    CHECK(run.outcome == EpisodeOutcome::kCleared);
    REQUIRE(run.record.steps.size() == 3);
    CHECK(run.record.steps[0]["relaxation"]["rung"] == 1);
    CHECK(run.record.steps[0]["relaxation"]["grasp_clearance_m"] == 0.0);
    CHECK_FALSE(run.record.steps[1].contains("relaxation"));  // alone, o1 needs no ladder
    CHECK(run.record.metrics["relaxed_actions"] == 1);
  }
  SECTION("without the ladder: no plan, each box blocked by the other") {
    ScriptedRobot robot({{objects, {}, {}}});
    c.relaxations.clear();
    const Run run = RunEpisode(&robot, c);
    CHECK(run.outcome == EpisodeOutcome::kNoPlan);
    CHECK(run.record.executed.empty());
    REQUIRE(run.record.steps.size() == 1);
    const auto& why = run.record.steps[0]["no_plan"]["objects"];
    REQUIRE(why.size() == 2);
    auto names = [](const nlohmann::json& facts, const std::string& fact) {
      for (const auto& f : facts)
        if (f == fact) return true;
      return false;
    };
    CHECK(names(why[0]["blocked_by"], "(block_grasp o1 o0)"));
    CHECK(names(why[1]["blocked_by"], "(block_grasp o0 o1)"));
  }
}

TEST_CASE("Executor: a push that leaves its object where it was is a loop, and its direction is forbidden", "[control][executor]") {
  // Two long boxes 3 cm apart: their grasps block each other on every rung, so the plan pushes one
  // of them apart. The scripted table never changes: the pushed box is seen back where its pushes
  // started, the second time a loop.
  const std::vector<sim::SceneObject> objects = {Box(0, 0.50, 0.0, kLong), Box(1, 0.50 + 0.04 + 0.03, 0.0, kLong)};
  ScriptedRobot robot({{objects, {}, {}}});
  ExecutorConfig c = GroundTruthConfig();
  c.max_state_repeats = 10;
  c.max_actions = 4;
  const Run run = RunEpisode(&robot, c);
  REQUIRE(run.record.executed.size() >= 3);
  CHECK(run.record.executed[0].rfind("(push ", 0) == 0);
  CHECK(run.record.executed[1] == run.record.executed[0]);  // nothing moved: the same push again
  const auto& step2 = run.record.steps[2];
  REQUIRE(step2.contains("push_loops_broken"));
  CHECK(run.record.metrics["loop_breaks"].get<int>() >= 1);
  CHECK(run.record.executed[2] != run.record.executed[0]);  // the loop's push is not planned again
}

TEST_CASE("Executor: backend failures end the episode and keep the record", "[control][executor]") {
  const std::vector<sim::SceneObject> two = {Box(0, 0.50, -0.10, kCube), Box(1, 0.55, 0.12, kCube)};
  SECTION("home not reachable at the start") {
    ScriptedRobot robot({{two, {}, {}}});
    robot.home_reachable = false;
    const Run run = RunEpisode(&robot, GroundTruthConfig());
    CHECK(run.outcome == EpisodeOutcome::kBackendFailure);
    CHECK(run.record.steps.empty());
    CHECK(run.record.metrics["error"].get<std::string>().find("could not reach home: scripted: joint 4 stuck") == 0);
    CHECK(run.record.metrics["objects_start"] == 2);
  }
  SECTION("a BackendFailure during the second action") {
    ScriptedRobot robot({{two, {}, {}}, {two, {0}, {}}});
    robot.throw_execute_call = 8;  // a grasp plays 6 trajectories: this is the second action's second
    const Run run = RunEpisode(&robot, GroundTruthConfig());
    CHECK(run.outcome == EpisodeOutcome::kBackendFailure);
    CHECK(run.record.outcome == "backend_failure");
    CHECK(run.record.executed.size() == 1);  // the failed one is not recorded as executed
    CHECK(run.record.steps.size() == 1);
    CHECK(run.record.metrics["error"] == "scripted: physics blew up");
    CHECK(run.record.metrics["grasps"] == 1);
    CHECK(run.final_callbacks == 1);
  }
  SECTION("a trajectory that stops short: counted, the arm sent home, the table sensed again") {
    ScriptedRobot robot({{two, {}, {}}, {two, {0}, {}}, {two, {0, 1}, {}}});
    robot.fail_execute_call = 2;
    const Run run = RunEpisode(&robot, GroundTruthConfig());
    CHECK(run.outcome == EpisodeOutcome::kCleared);
    CHECK(run.record.metrics["failed_executions"] == 1);
    CHECK(robot.home_calls == 2);  // at the start and after the failure
    REQUIRE(run.record.steps.size() == 4);
    CHECK(run.record.steps[0]["execution"]["completed"] == false);
    CHECK(run.record.steps[0]["execution"]["message"] == "scripted: stopped short");
    CHECK(run.record.executed[1] == run.record.executed[0]);  // tried again
  }
  SECTION("the camera fails") {
    ScriptedRobot robot({{two, {}, {}}});
    robot.throw_on_sense = true;
    ExecutorConfig c;  // depth perception senses every step
    const Run run = RunEpisode(&robot, c);
    CHECK(run.outcome == EpisodeOutcome::kBackendFailure);
    CHECK(run.record.metrics["error"] == "scripted: camera gone");
  }
}

TEST_CASE("Executor: depth perception on frames rendered by the synthetic Kinect", "[control][executor][render]") {
  // Two frames rendered once: the table with one box, then the empty table. No ground truth (a real
  // robot): the episode ends cleared on the empty frame.
  sim::Scene scene = sim::LoadScene(DataPath("scenes/isolated_box.json"));
  std::vector<perception::DepthFrame> frames;
  {
    sim::SimWorld world(scene);
    sim::SyntheticKinect kinect(world.model(), sim::KinectConfig{}, 7);
    frames.push_back(kinect.Capture(world.data()));
  }
  {
    sim::Scene empty = scene;
    empty.objects.clear();
    sim::SimWorld world(empty);
    sim::SyntheticKinect kinect(world.model(), sim::KinectConfig{}, 7);
    frames.push_back(kinect.Capture(world.data()));
  }
  ScriptedRobot robot({{scene.objects, {}, {}}, {scene.objects, {}, {}}}, frames);
  const Run run = RunEpisode(&robot, ExecutorConfig{}, /*with_truth=*/false);
  CHECK(run.outcome == EpisodeOutcome::kCleared);
  REQUIRE(run.record.executed.size() == 1);
  CHECK(run.record.executed[0].rfind("(grasp ", 0) == 0);
  REQUIRE(run.record.steps.size() == 2);
  CHECK(run.record.steps[0]["perception"]["objects"] == 1);
  CHECK_FALSE(run.record.metrics.contains("removed"));  // no ground truth, no removal metrics
  CHECK(robot.senses == 2);

  SECTION("a frame without a table: perception_failed") {
    perception::DepthFrame blank = frames[0];
    std::fill(blank.depth_m.begin(), blank.depth_m.end(), std::numeric_limits<float>::quiet_NaN());
    ScriptedRobot blind({{scene.objects, {}, {}}}, {blank});
    const Run r = RunEpisode(&blind, ExecutorConfig{}, false);
    CHECK(r.outcome == EpisodeOutcome::kPerceptionFailed);
    REQUIRE(r.record.steps.size() == 1);
    CHECK(r.record.steps[0]["perception"]["status"] != "ok");
  }
}

TEST_CASE("Executor: stepped from outside, with the caller's own actions", "[control][executor]") {
  const std::vector<sim::SceneObject> two = {Box(0, 0.50, -0.10, kCube), Box(1, 0.55, 0.12, kCube)};
  ScriptedRobot robot({{two, {}, {}}, {two, {1}, {}}, {two, {0, 1}, {}}});
  const Kinematics kinematics;
  Executor executor(&robot, &robot, &kinematics, DefaultWorldSpec(), GroundTruthConfig());
  EpisodeRecord record;
  REQUIRE(executor.Begin(&record));
  CHECK_FALSE(executor.done());
  CHECK(executor.decision() == nullptr);
  REQUIRE(executor.Observe());
  const Decision* d = executor.decision();
  REQUIRE(d != nullptr);
  CHECK(d->chosen.is_grasp());
  CHECK(d->chosen.Text() == d->plan->plan.front().Text());
  const std::vector<Action> legal = executor.LegalActions();
  std::set<std::string> texts;
  for (const Action& a : legal) texts.insert(a.Text());
  CHECK(texts.count("(grasp o0)") == 1);
  CHECK(texts.count("(grasp o1)") == 1);
  CHECK(texts.size() == 2 + 2 * 4);  // two grasps, every push of both

  // Bad actions are refused and change nothing.
  CHECK_THROWS_WITH(executor.Act(Action::Grasp(ObjectId(7))), Catch::Contains("no object o7") && Catch::Contains("o0 o1"));
  CHECK_THROWS_WITH(executor.Act(Action::Push(ObjectId(0), 5)), Catch::Contains("direction must be 0..3"));
  CHECK_THROWS_WITH(executor.Act(Action::Push(ObjectId(0), 1, -0.1)), Catch::Contains("length_m"));
  REQUIRE(executor.decision() != nullptr);
  CHECK(record.steps.empty());

  // The caller grasps o1 first, whatever the plan said.
  CHECK(executor.Act(Action::Grasp(ObjectId(1))));
  REQUIRE(record.steps.size() == 1);
  CHECK(record.steps[0]["action"] == "(grasp o1)");
  CHECK(record.steps[0]["action_source"] == "caller");
  CHECK(executor.decision() == nullptr);
  CHECK_THROWS_AS(executor.Act(), Error);  // no decision before Observe()
  // Then the policy's own choice; then the table is clear.
  CHECK(executor.Step());
  CHECK(record.executed == std::vector<std::string>{"(grasp o1)", "(grasp o0)"});
  CHECK_FALSE(record.steps[1].contains("action_source"));
  CHECK_FALSE(executor.Step());
  CHECK(executor.done());
  CHECK(executor.outcome() == EpisodeOutcome::kCleared);
  CHECK(record.outcome == "cleared");
  CHECK(record.metrics["removed"] == 2);
  CHECK_FALSE(executor.Observe());
}

TEST_CASE("Executor: typed actions from plan steps", "[control][executor]") {
  const sim::Scene scene = [] {
    sim::Scene s;
    s.world = DefaultWorldSpec();
    s.objects = {Box(3, 0.5, 0.0, kCube)};
    return s;
  }();
  const planning::GripperModel gripper(DefaultGripperDimensions());
  const planning::SymbolicState state =
      planning::ComputeSymbolicState(sim::GroundTruthTabletopScene(scene), gripper, ExecutorPredicateDefaults());
  const Action g = ActionFromPlanStep({"grasp", {"o3"}}, state);
  CHECK(g.is_grasp());
  CHECK(g.object == ObjectId(3));
  CHECK(g.Text() == "(grasp o3)");
  const Action p = ActionFromPlanStep({"push", {"o3", "dir2"}}, state);
  CHECK_FALSE(p.is_grasp());
  CHECK(p.direction == 1);  // planning::DirectionNames: dir1..dir4
  CHECK(p.length_m == Approx(state.objects[0].geometry.push[1].length_m));
  CHECK(p.direction_B.isApprox(state.objects[0].geometry.push[1].direction_B));
  CHECK(p.Text() == "(push o3 dir2)");
  CHECK_THROWS_WITH(ActionFromPlanStep({"grasp", {"o9"}}, state), Catch::Contains("no such object"));
  CHECK_THROWS_WITH(ActionFromPlanStep({"push", {"o3", "dir7"}}, state), Catch::Contains("unknown direction"));
  CHECK_THROWS_WITH(ActionFromPlanStep({"wave", {"o3"}}, state), Catch::Contains("not a grasp or a push"));
}
