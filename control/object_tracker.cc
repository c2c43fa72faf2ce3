#include "control/object_tracker.h"

#include <algorithm>
#include <tuple>

namespace declutter::control {

std::vector<ObjectId> ObjectTracker::Assign(const std::vector<Eigen::Vector3d>& centroids_B) {
  struct Candidate {
    double distance;
    ObjectId id;
    std::size_t detection;
  };
  std::vector<Candidate> candidates;
  for (const auto& [id, p] : last_) {
    for (std::size_t d = 0; d < centroids_B.size(); ++d) {
      const double dist = (centroids_B[d] - p).norm();
      if (dist <= config_.max_match_distance_m) candidates.push_back({dist, id, d});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.distance, a.id, a.detection) < std::tie(b.distance, b.id, b.detection);
  });
  std::vector<ObjectId> assigned(centroids_B.size());
  std::map<ObjectId, bool> used;
  for (const auto& c : candidates) {
    if (assigned[c.detection].valid() || used[c.id]) continue;
    assigned[c.detection] = c.id;
    used[c.id] = true;
  }
  // New objects get ids in an order of their positions, not of the detections (which follows the
  // segmentation's internals and can change with sensor noise): the names, and so the planner's
  // tie-breaking between equally good actions, stay the same from run to run. The sort key is a
  // skew direction, so that objects lined up along x or y (as in hand-made scenes) never tie.
  std::vector<std::size_t> fresh;
  for (std::size_t d = 0; d < centroids_B.size(); ++d)
    if (!assigned[d].valid()) fresh.push_back(d);
  auto key = [&](std::size_t d) { return 0.55 * centroids_B[d].x() + 0.83 * centroids_B[d].y(); };
  std::stable_sort(fresh.begin(), fresh.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  for (std::size_t d : fresh) assigned[d] = ObjectId(next_id_++);
  std::map<ObjectId, Eigen::Vector3d> next;
  for (std::size_t d = 0; d < centroids_B.size(); ++d) next[assigned[d]] = centroids_B[d];
  last_ = std::move(next);
  return assigned;
}

void ObjectTracker::NotePush(ObjectId id, const Eigen::Vector3d& displacement_B) {
  auto it = last_.find(id);
  if (it != last_.end()) it->second += displacement_B;
}

void ObjectTracker::NoteRemoved(ObjectId id) { last_.erase(id); }

}  // namespace declutter::control
