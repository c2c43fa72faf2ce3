// Backend failures (README "Exit codes", control/backend.h): a physics blow-up in the simulator is a
// BackendFailure, and the executor ends such an episode as backend_failure with its record intact.

#include <catch2/catch.hpp>

#include <mujoco/mujoco.h>

#include <string>

#include "common/paths.h"
#include "common/world_spec.h"
#include "control/backend.h"
#include "control/executor.h"
#include "control/kinematics.h"
#include "sim/scene_io.h"
#include "sim/sim_backend.h"
#include "sim/sim_ground_truth.h"
#include "sim/world.h"

using namespace declutter;

namespace {

// Blows the world up the way MuJoCo does when it diverges: object 0 suddenly flies off at 200 m/s.
void BlowUp(sim::SimWorld* world) {
  const int joint = mj_name2id(world->model(), mjOBJ_JOINT, "object_0");
  REQUIRE(joint >= 0);
  world->data()->qvel[world->model()->jnt_dofadr[joint]] = 200.0;
}

}  // namespace

TEST_CASE("SimBackend throws BackendFailure on a physics blow-up, in execute, home and gripper", "[control][sim]") {
  const sim::Scene scene = sim::LoadScene(DataPath("scenes/isolated_box.json"));
  {
    sim::SimWorld world(scene);
    sim::SimBackend backend(&world);
    const control::JointVector q = backend.joints();
    BlowUp(&world);
    CHECK_THROWS_AS(backend.execute(control::MinimumJerkMove(q, q + control::JointVector::Constant(0.1), 1.0, 1.0)),
                    control::BackendFailure);
    // Once unstable, every later motion refuses with the same failure rather than a failed report.
    CHECK_THROWS_AS(backend.home(), control::BackendFailure);
  }
  {
    sim::SimWorld world(scene);
    sim::SimBackend backend(&world);
    BlowUp(&world);
    CHECK_THROWS_AS(backend.gripper(control::GripperCommand::kClose), control::BackendFailure);
  }
}

TEST_CASE("The executor ends an episode whose simulation blows up as backend_failure and keeps its record",
          "[control][sim]") {
  const sim::Scene scene = sim::LoadScene(DataPath("scenes/isolated_box.json"));
  sim::SimWorld world(scene);
  int frames = 0;
  // The first frame is taken on a sound world; right after it the simulation diverges, so the first
  // action's motion meets the blow-up.
  sim::SimBackend backend(&world, {}, [&](sim::SimWorld& w) {
    perception::DepthFrame frame;
    frame.depth_m.assign(frame.size(), 1.0f);
    if (++frames == 1) BlowUp(&w);
    return frame;
  });
  sim::SimGroundTruth truth(&world);
  const control::Kinematics kinematics;
  control::ExecutorConfig config;
  config.perception = control::PerceptionMode::kGroundTruth;
  control::Executor executor(&backend, &truth, &kinematics, scene.world, config);
  int records = 0;
  executor.on_step = [&](const control::EpisodeRecord&, const control::StepArtifacts&) { ++records; };
  control::EpisodeRecord record;
  const control::EpisodeOutcome outcome = executor.Run(&record);
  CHECK(outcome == control::EpisodeOutcome::kBackendFailure);
  CHECK(record.outcome == "backend_failure");
  CHECK(record.metrics.at("error").get<std::string>().find("simulation unstable") != std::string::npos);
  CHECK(record.metrics.at("objects_start") == 1);
  CHECK(records >= 1);  // the final record was handed to the writer
}
