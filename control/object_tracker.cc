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
  std::map<ObjectId, Eigen::Vector3d> next;
  for (std::size_t d = 0; d < centroids_B.size(); ++d) {
    if (!assigned[d].valid()) assigned[d] = ObjectId(next_id_++);
    next[assigned[d]] = centroids_B[d];
  }
  last_ = std::move(next);
  return assigned;
}

void ObjectTracker::NotePush(ObjectId id, const Eigen::Vector3d& displacement_B) {
  auto it = last_.find(id);
  if (it != last_.end()) it->second += displacement_B;
}

void ObjectTracker::NoteRemoved(ObjectId id) { last_.erase(id); }

}  // namespace declutter::control
