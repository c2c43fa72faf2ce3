#include "tools/sim_episode.h"

#include <cstdio>

#include "common/error.h"
#include "common/hash.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "planning/backtracking.h"
#include "sim/scene_io.h"
#include "tools/episode_seed.h"

namespace declutter::tools {

std::string EpisodeConfigHash(const nlohmann::json& effective_config, const nlohmann::json& sensor) {
  return HashHex(effective_config.dump() + "|" + sensor.dump() + "|" + ReadTextFile(DataPath("models/gripper.json")) + "|" +
                 planning::TableClearingDomainPddl());
}

void SetSceneFromRecordText(const sim::Scene& scene, EpisodeSpec* spec) {
  spec->scene_json = ParseJson(sim::SceneToText(scene), "scene");
  spec->scene = sim::SceneFromJson(spec->scene_json, "scene", DefaultWorldSpec());
}

SimEpisode::SimEpisode(const EpisodeSpec& spec, const EpisodeOutputOptions& output, const std::string& command_line)
    : output_(output) {
  world_ = std::make_unique<sim::SimWorld>(spec.scene);
  kinect_config_ = spec.kinect;
  kinect_config_.noise.enabled = spec.noise;
  kinect_ = std::make_unique<sim::SyntheticKinect>(world_->model(), kinect_config_, EpisodeKinectSeed(spec.seed));
  backend_ = std::make_unique<sim::SimBackend>(world_.get(), sim::SimBackendConfig{},
                                               [this](sim::SimWorld& w) { return kinect_->Capture(w.data()); });
  truth_ = std::make_unique<sim::SimGroundTruth>(world_.get());
  executor_ = std::make_unique<control::Executor>(backend_.get(), truth_.get(), &kinematics_, spec.scene.world, spec.config);

  const nlohmann::json effective = ConfigToJson(spec.config);
  const nlohmann::json kinect = ConfigToJson(kinect_config_);
  record_.header = {{"format", "declutter-episode-1"},
                    {"build_revision", BuildRevision()},
                    {"command", command_line},
                    {"seed", spec.seed},
                    {"noise", spec.noise},
                    {"images", output.images},
                    {"config", spec.config_json},
                    {"effective_config", effective},
                    {"config_hash", EpisodeConfigHash(effective, {{"kinect", kinect}, {"noise", spec.noise}})},
                    {"kinect", kinect},
                    {"scene", spec.scene_json},
                    {"scene_hash", HashHex(spec.scene_json.dump())}};
  if (!output_.dir.empty()) writer_ = std::make_unique<EpisodeWriter>(output_);
  // The rollout video: the world's state sampled at the frame rate of simulated time while it runs
  // (the observer only reads, so the episode is the same with and without it).
  if (writer_ && output_.video) {
    trace_ = std::make_unique<sim::StateTrace>(world_->model(), output_.video_fps);
    world_->set_step_observer([t = trace_.get()](const mjData& d) { t->Observe(d); });
    writer_->AttachVideo(world_->model(), trace_.get());
  }
  executor_->on_step = [this](const control::EpisodeRecord& r, const control::StepArtifacts& a) {
    if (writer_) writer_->OnStep(r, a);
    last_artifacts_ = a;
    if (on_step) on_step(r, a);
  };
}

SimEpisode::~SimEpisode() {
  if (world_) world_->set_step_observer({});
}

control::EpisodeOutcome SimEpisode::Run() {
  control::EpisodeOutcome outcome;
  try {
    outcome = executor_->Run(&record_);
  } catch (...) {
    FinishCrashed();
    throw;
  }
  world_->set_step_observer({});
  return outcome;
}

std::string SimEpisode::Finish() {
  world_->set_step_observer({});
  return writer_ ? writer_->Finish(record_) : std::string();
}

void SimEpisode::FinishCrashed() {
  world_->set_step_observer({});
  record_.outcome = "crashed";
  if (!writer_) return;
  try {
    writer_->Finish(record_);  // keep what was recorded so far
  } catch (const OutputError& e) {
    // The disk is full (or the folder gone): the record of the last step written stays as it was.
    std::fprintf(stderr, "declutter: could not write the final record: %s\n", e.what());
  }
}

}  // namespace declutter::tools
