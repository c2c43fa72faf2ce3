// libFuzzer harness: every config loader. Each input is offered to each loader (each rejects the
// others' keys by name, so coverage guides the fuzzer into all of them): the executor config (with its
// nested segmentation, predicates, geometry and motion configs), the segmentation, predicate, scene
// generator, controller, Kinect, IK, search, Fast Downward and random-problem configs, the camera
// intrinsics, models/world.json and models/gripper.json, and with ROS the RosBackend config.
// Seeds: models/, control/ros/wam_ros.json, fuzz/seeds/configs/ (tools/fuzz.sh configs).

#include <cstddef>
#include <cstdint>

#include "common/gripper_dimensions.h"
#include "common/json_reader.h"
#include "common/world_spec.h"
#include "control/executor.h"
#include "control/ik.h"
#include "control/motion.h"
#include "fuzz/fuzz_util.h"
#include "perception/frame_io.h"
#include "pddl/fast_downward.h"
#include "pddl/search.h"
#include "perception/tabletop.h"
#include "planning/object_geometry.h"
#include "planning/predicates.h"
#include "planning/table_problem_generator.h"
#include "sim/kinect.h"
#include "sim/scene_generator.h"
#include "sim/world.h"
#ifdef DECLUTTER_WITH_ROS
#include "control/ros/ros_config.h"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace declutter;
  nlohmann::json j;
  try {
    j = ParseJson(fuzz::Text(data, size), "fuzz.json");
  } catch (const BadInput&) {
    return 0;
  }
  const std::string src = "fuzz.json";
  fuzz::ExpectAcceptOrBadInput("executor config", [&] {
    const auto c = ConfigFromJson<control::ExecutorConfig>(j, src);
    ConfigFromJson<control::ExecutorConfig>(ConfigToJson(c), "round trip");  // what is accepted reads back
  });
  fuzz::ExpectAcceptOrBadInput("segmentation config", [&] { ConfigFromJson<perception::SegmentationConfig>(j, src); });
  fuzz::ExpectAcceptOrBadInput("predicate config", [&] { ConfigFromJson<planning::PredicateConfig>(j, src); });
  fuzz::ExpectAcceptOrBadInput("geometry config", [&] { ConfigFromJson<planning::ObjectGeometryConfig>(j, src); });
  fuzz::ExpectAcceptOrBadInput("generator config", [&] { sim::GeneratorConfigOverSet(j, src); });
  fuzz::ExpectAcceptOrBadInput("controller config", [&] { ConfigFromJson<sim::ControllerConfig>(j, src); });
  fuzz::ExpectAcceptOrBadInput("kinect config", [&] { ConfigFromJson<sim::KinectConfig>(j, src); });
  fuzz::ExpectAcceptOrBadInput("camera intrinsics", [&] { ConfigFromJson<perception::CameraIntrinsics>(j, src); });
  fuzz::ExpectAcceptOrBadInput("ik config", [&] { ConfigFromJson<control::IkConfig>(j, src); });
  fuzz::ExpectAcceptOrBadInput("motion config", [&] { ConfigFromJson<control::MotionConfig>(j, src); });
  fuzz::ExpectAcceptOrBadInput("search limits", [&] { ConfigFromJson<pddl::SearchLimits>(j, src); });
  fuzz::ExpectAcceptOrBadInput("fast downward config", [&] { ConfigFromJson<pddl::FastDownwardConfig>(j, src); });
  fuzz::ExpectAcceptOrBadInput("random problem config", [&] { ConfigFromJson<planning::RandomProblemConfig>(j, src); });
  // File loaders read a path: the input goes through a scratch file.
  const std::string path = fuzz::ScratchPath("config.json");
  fuzz::WriteBytes(path, data, size);
  fuzz::ExpectAcceptOrBadInput("world spec", [&] { LoadWorldSpec(path); });
  fuzz::ExpectAcceptOrBadInput("gripper dimensions", [&] { LoadGripperDimensions(path); });
#ifdef DECLUTTER_WITH_ROS
  fuzz::ExpectAcceptOrBadInput("ros backend config", [&] {
    const control::RosBackendConfig c = ConfigFromJson<control::RosBackendConfig>(j, src);
    ConfigFromJson<control::RosBackendConfig>(ConfigToJson(c), "round trip");
  });
#endif
  return 0;
}
