#pragma once
/// @file
/// Object identity across the steps of an episode (issue 8): detections of a new frame get the ids of
/// the objects they continue, matched by nearest centroid, with the last push's displacement applied
/// to the pushed object's predicted position first. Unmatched detections get fresh ids.

#include <Eigen/Core>

#include <map>
#include <vector>

#include "common/config_fields.h"
#include "common/ids.h"

namespace declutter::control {

/// Parameters of the tracker.
#define DECLUTTER_TRACKER_CONFIG_FIELDS(FIELD)                                                                         \
  FIELD(double, max_match_distance_m, 0.08, Positive(), "a detection farther than this from every prediction is new")
struct TrackerConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_TRACKER_CONFIG_FIELDS)
};

/// Tracks objects frame to frame. State: the last known centroid of every live object.
class ObjectTracker {
 public:
  explicit ObjectTracker(TrackerConfig config = {}) : config_((ValidateConfig(config, "TrackerConfig"), config)) {}

  /// Assigns ids to `centroids_B` (one per detection, in detection order) and returns them. Matching
  /// is greedy by increasing distance between predictions and detections (deterministic; ties broken
  /// by id then detection index). New objects are numbered in the order of their positions (along a
  /// skew direction in the table plane), not of the detections. Objects not seen again are forgotten.
  std::vector<ObjectId> Assign(const std::vector<Eigen::Vector3d>& centroids_B);

  /// Tells the tracker that object `id` is being pushed by `displacement_B`: its next prediction moves.
  void NotePush(ObjectId id, const Eigen::Vector3d& displacement_B);
  /// Tells the tracker that object `id` was grasped and removed: it is forgotten.
  void NoteRemoved(ObjectId id);

  /// The last known centroids of the live objects.
  const std::map<ObjectId, Eigen::Vector3d>& objects() const { return last_; }

 private:
  TrackerConfig config_;
  std::map<ObjectId, Eigen::Vector3d> last_;
  std::int32_t next_id_ = 0;
};

}  // namespace declutter::control
