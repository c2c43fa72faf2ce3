#pragma once
/// @file
/// What the executor perceives and decides, as RViz markers (visualization_msgs/MarkerArray), one
/// array per step (`declutter run --backend ros` publishes it on RosBackendConfig::markers_topic;
/// `control/ros/declutter.rviz` shows it). Include only from .cc files (ROS headers).
///
/// Every array starts with a DELETEALL (the previous step's markers go) and then holds, in the
/// frame `frame_id` (the robot base frame B):
/// - ns "segments", id = object id: the object's measured points (POINTS, one colour per id);
/// - ns "labels", id = object id: its PDDL name ("o3") above it (TEXT_VIEW_FACING);
/// - ns "grasps", id = object id: an arrow from the pre-grasp to the grasp TCP, green when the grasp
///   is free, red when blocked (a block_grasp fact, also a self-block: too wide or too low);
/// - ns "pushes", id = 4 * object id + k (k = 0..3 for dir1..dir4): an arrow along the push from
///   the object's centre, its length the push length, green when free, red when blocked (a block_dir fact);
/// - ns "push_lengths", same ids: the push's name and length in centimetres;
/// - ns "chosen", id 0: the chosen action's text above the table, and id 1: its arrow (thick, yellow)
///   (absent when the step chose nothing).

#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "control/executor.h"
#include "perception/tabletop_scene.h"
#include "planning/symbolic_state.h"

namespace declutter::control {

/// The markers of one step (see the file comment). `chosen` may be null.
visualization_msgs::MarkerArray StepMarkers(const perception::TabletopScene& scene, const planning::SymbolicState& state,
                                            const Action* chosen, const std::string& frame_id, const ros::Time& stamp);

}  // namespace declutter::control

#include <ros/ros.h>

namespace declutter::control {

/// Publishes StepMarkers for every step that has a symbolic state on a latched topic (RViz joining
/// late sees the last step). Needs this process's ROS node (EnsureRosNode; RosBackend starts it).
class StepMarkerPublisher {
 public:
  /// Advertises `topic` (visualization_msgs/MarkerArray); markers are in `frame_id`.
  StepMarkerPublisher(const std::string& topic, std::string frame_id);
  /// The step's markers (nothing when the step has no state: an empty table, a perception failure).
  void OnStep(const StepArtifacts& artifacts);
  /// Arrays published so far.
  int published() const { return published_; }

 private:
  ros::NodeHandle nh_;
  ros::Publisher pub_;
  std::string frame_id_;
  int published_ = 0;
};

}  // namespace declutter::control
