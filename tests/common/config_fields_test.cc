// Config fields declared once (common/config_fields.h): the machinery's checks and units, reading with
// paths, the field table, and the walk (tests/common/config_walk.h) over every config declared with
// it but the ROS one (tests/ros/ros_config_test.cc).

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "tests/common/config_walk.h"
#include "common/error.h"
#include "control/executor.h"
#include "common/video_encoder.h"
#include "control/ik.h"
#include "control/kinematics.h"
#include "control/object_tracker.h"
#include "control/motion.h"
#include "pddl/fast_downward.h"
#include "pddl/search.h"
#include "perception/evaluation.h"
#include "perception/tabletop.h"
#include "planning/object_geometry.h"
#include "planning/predicates.h"
#include "planning/table_problem_generator.h"
#include "sim/ground_truth.h"
#include "sim/kinect.h"
#include "sim/scene_generator.h"
#include "sim/sim_backend.h"
#include "sim/world.h"

using namespace declutter;
using namespace declutter::field_checks;

using declutter::testing::NamesPath;
using declutter::testing::RejectionOf;
using declutter::testing::Walk;


TEST_CASE("FieldCheck describes its range and names the value that breaks it", "[common][config]") {
  CHECK(Positive().Describe() == "> 0");
  CHECK(NonNegative().Describe() == ">= 0");
  CHECK(InRange(1, 10).Describe() == "in [1, 10]");
  CHECK(InRangeBelowHigh(0, 1).Describe() == "in [0, 1)");
  CHECK(InRangeAboveLow(0, M_PI / 2).Describe() == "in (0, pi/2]");
  CHECK(OneOf("a", "b").Describe() == "one of \"a\", \"b\"");
  CHECK(Any().Describe().empty());
  CHECK(Positive().Violation(0.0) == "must be > 0 (got 0)");
  CHECK(Positive().Violation(1e-9).empty());
  CHECK_FALSE(NonNegative().Violation(std::nan("")).empty());
  CHECK(InRangeBelowHigh(0, 1).Violation(1.0) == "must be in [0, 1) (got 1)");
  CHECK(OneOf("a", "b").Violation(std::string("c")) == "must be one of \"a\", \"b\" (got \"c\")");
  CHECK(NonNegative().Required().Describe() == ">= 0 (required)");
}

TEST_CASE("A field's unit is its name's suffix", "[common][config]") {
  CHECK(FieldUnit("voxel_resolution_m") == "m");
  CHECK(FieldUnit("table_max_tilt_rad") == "rad");
  CHECK(FieldUnit("planner_time_limit_s") == "s");
  CHECK(FieldUnit("joint_velocity_rad_per_s") == "rad/s");
  CHECK(FieldUnit("joint_acceleration_rad_per_s2") == "rad/s^2");
  CHECK(FieldUnit("cartesian_speed_m_per_s") == "m/s");
  CHECK(FieldUnit("cost_gain_per_m") == "1/m");
  CHECK(FieldUnit("max_iterations").empty());
  CHECK(FieldUnit("m").empty());
}

TEST_CASE("Reading names the file and path, keeps absent fields, and validates after reading", "[common][config]") {
  const control::ExecutorConfig c = ConfigFromJson<control::ExecutorConfig>(
      nlohmann::json::parse(R"({"_comment": "a note", "segmentation": {"voxel_resolution_m": 0.004}, "push": "off"})"), "a.json");
  CHECK(c.segmentation.voxel_resolution_m == 0.004);
  CHECK(c.segmentation.seed_resolution_m == 0.02);  // default kept
  CHECK(c.push == control::PushMode::kOff);
  CHECK(c.predicates.grasp_clearance_m == 0.01);  // the executor's own default for a nested config
  CHECK(RejectionOf<control::ExecutorConfig>(nlohmann::json::parse(R"({"segmentation": {"voxel_resolution_m": -0.1}})")) ==
        "walk.json: $.segmentation.voxel_resolution_m: must be > 0 (got -0.1)");
  // A check between fields names the field it is about.
  CHECK(RejectionOf<control::ExecutorConfig>(nlohmann::json::parse(R"({"segmentation": {"seed_resolution_m": 0.004}})"))
            .find("walk.json: $.segmentation.seed_resolution_m: must exceed voxel_resolution_m") == 0);
  CHECK(RejectionOf<control::ExecutorConfig>(nlohmann::json::parse(R"({"motion": {"ik": {"max_iterations": 0}}})")) ==
        "walk.json: $.motion.ik.max_iterations: must be in [1, 100000] (got 0)");
  CHECK(RejectionOf<control::ExecutorConfig>(nlohmann::json::parse(R"({"push": "sometimes"})")) ==
        "walk.json: $.push: must be one of \"until-graspable\", \"fixed\", \"off\" (got \"sometimes\")");
  // A config built in code is validated with its own name for the document.
  control::IkConfig ik;
  ik.max_step_rad = 0;
  CHECK_THROWS_WITH(ValidateConfig(ik, "IkConfig"), "IkConfig: $.max_step_rad: must be > 0 (got 0)");
}

TEST_CASE("Every config writes its defaults, reads them back, and rejects bad fields by JSON path", "[common][config]") {
  Walk<control::ExecutorConfig>("executor");
  Walk<perception::SegmentationConfig>("segmentation");
  Walk<planning::PredicateConfig>("predicates");
  Walk<planning::ObjectGeometryConfig>("geometry");
  Walk<control::MotionConfig>("motion");
  Walk<control::IkConfig>("ik");
  Walk<control::Relaxation>("relaxation");
  Walk<sim::KinectConfig>("kinect");
  Walk<sim::KinectNoiseConfig>("kinect noise");
  Walk<sim::RendererConfig>("renderer");
  Walk<perception::CameraIntrinsics>("camera intrinsics");
  Walk<sim::SimWorldConfig>("sim world");
  Walk<sim::ControllerConfig>("controller");
  Walk<sim::SimBackendConfig>("sim backend");
  Walk<sim::GroundTruthConfig>("ground truth");
  Walk<sim::GeneratorConfig>("generator");
  Walk<control::KinematicsConfig>("kinematics");
  Walk<control::TrackerConfig>("tracker");
  Walk<perception::EvaluationConfig>("evaluation");
  Walk<VideoEncoderConfig>("video encoder");
  Walk<pddl::SearchLimits>("search limits");
  Walk<pddl::FastDownwardConfig>("fast downward");
  Walk<planning::RandomProblemConfig>("random problem");
}

TEST_CASE("The field table lists nested fields with their effective defaults", "[common][config]") {
  const std::vector<ConfigFieldRow> rows = ConfigFieldRows<control::ExecutorConfig>();
  const auto find = [&](const std::string& key) -> const ConfigFieldRow* {
    for (const ConfigFieldRow& r : rows)
      if (r.key == key) return &r;
    return nullptr;
  };
  const ConfigFieldRow* clearance = find("predicates.grasp_clearance_m");
  REQUIRE(clearance);
  CHECK(clearance->value == 0.01);  // the executor's default, not the thesis' 0.02
  CHECK(clearance->unit == "m");
  CHECK(clearance->json_path == "$.predicates.grasp_clearance_m");
  REQUIRE(find("predicates.geometry.push_length_rule"));
  CHECK(find("predicates.geometry.push_length_rule")->choices == std::vector<std::string>{"until_graspable", "fixed_multiple"});
  REQUIRE(find("motion.ik.restart_seed"));
  const ConfigFieldRow* rung = find("relaxations[].grasp_clearance_m");
  REQUIRE(rung);
  CHECK(rung->json_pointer == "/relaxations/0/grasp_clearance_m");
  const std::string text = ConfigHelpText(rows);
  CHECK(text.find("segmentation.voxel_resolution_m") != std::string::npos);
  CHECK(text.find("> 0; VCCS voxel size") != std::string::npos);
}
