#pragma once
/// @file
/// One simulated episode as `declutter run` sets it up: the MuJoCo world of a scene, the synthetic
/// Kinect seeded from the episode seed, SimBackend, the simulator's ground truth, the executor and
/// the record's header. Shared by the CLI (`run`, `replay`) and the Python module, so an episode
/// stepped from Python is the CLI's episode.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>

#include "control/executor.h"
#include "control/kinematics.h"
#include "sim/kinect.h"
#include "sim/rollout_video.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#include "sim/sim_ground_truth.h"
#include "sim/world.h"
#include "tools/episode_output.h"

namespace declutter::tools {

/// What an episode is run from.
struct EpisodeSpec {
  sim::Scene scene;
  nlohmann::json scene_json;  ///< exactly what the record stores; `scene` is read from it
  std::uint64_t seed = 0;
  bool noise = true;            ///< overrides kinect.noise.enabled
  sim::KinectConfig kinect;     ///< the synthetic Kinect (`run --kinect-config`; the record's "kinect")
  control::ExecutorConfig config;
  nlohmann::json config_json = nlohmann::json::object();  ///< the config file's JSON merged with the options
};

/// The record's "config_hash": of everything that configures the episode besides the scene and the
/// seed: the effective executor config (every field, ConfigToJson), `sensor` (the record's "kinect"
/// and "noise"; null with a real robot), models/gripper.json and the planning domain file.
std::string EpisodeConfigHash(const nlohmann::json& effective_config, const nlohmann::json& sensor);

/// The scene as its record stores it: `scene` through its text and back, so that a replay starts
/// from bit-identical poses. Sets spec->scene_json and spec->scene.
void SetSceneFromRecordText(const sim::Scene& scene, EpisodeSpec* spec);

/// A simulated episode, ready to Begin. `output.dir` empty: no files are written (on_step still
/// runs, so the loop senses exactly as with a directory).
class SimEpisode {
 public:
  SimEpisode(const EpisodeSpec& spec, const EpisodeOutputOptions& output, const std::string& command_line);
  ~SimEpisode();

  control::Executor& executor() { return *executor_; }
  control::EpisodeRecord& record() { return record_; }
  sim::SimWorld& world() { return *world_; }
  const sim::KinectConfig& kinect_config() const { return kinect_config_; }
  /// The artifacts of the last step (valid until the next step; empty before the first).
  const control::StepArtifacts& last_artifacts() const { return last_artifacts_; }
  /// Called after the writer on every step (the Python module keeps the artifacts it needs).
  std::function<void(const control::EpisodeRecord&, const control::StepArtifacts&)> on_step;

  /// Runs the whole episode (Executor::Run) and finishes the files.
  control::EpisodeOutcome Run();
  /// Writes the final record (and contact sheet, video); returns the writer's note on the video.
  std::string Finish();
  /// Marks the record as crashed and writes what was recorded so far.
  void FinishCrashed();

 private:
  EpisodeOutputOptions output_;
  sim::KinectConfig kinect_config_;
  std::unique_ptr<sim::SimWorld> world_;
  std::unique_ptr<sim::SyntheticKinect> kinect_;
  std::unique_ptr<sim::SimBackend> backend_;
  std::unique_ptr<sim::SimGroundTruth> truth_;
  control::Kinematics kinematics_;
  std::unique_ptr<control::Executor> executor_;
  std::unique_ptr<EpisodeWriter> writer_;
  std::unique_ptr<sim::StateTrace> trace_;  // the rollout video's samples (output.video)
  control::EpisodeRecord record_;
  control::StepArtifacts last_artifacts_;
};

}  // namespace declutter::tools
