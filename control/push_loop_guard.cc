#include "control/push_loop_guard.h"

namespace declutter::control {

void PushLoopGuard::NotePush(ObjectId id, const Eigen::Vector3d& from_B, const Eigen::Vector3d& direction_B) {
  pushes_[id].push_back({from_B, direction_B.normalized()});
}

void PushLoopGuard::NoteGrasp() {
  pushes_.clear();
  forbidden_.clear();
}

std::vector<Eigen::Vector3d> PushLoopGuard::Check(ObjectId id, const Eigen::Vector3d& centroid_B) {
  std::vector<Eigen::Vector3d> out;
  auto it = pushes_.find(id);
  if (it == pushes_.end() || it->second.size() < 2) return out;
  std::vector<Push>& pushes = it->second;
  for (auto p = pushes.begin(); p != pushes.end();) {
    if ((p->from_B - centroid_B).head<2>().norm() < return_distance_m_) {
      forbidden_[id].push_back(p->direction_B);
      out.push_back(p->direction_B);
      ++breaks_;
      p = pushes.erase(p);
    } else {
      ++p;
    }
  }
  return out;
}

bool PushLoopGuard::Forbidden(ObjectId id, const Eigen::Vector3d& direction_B) const {
  const auto it = forbidden_.find(id);
  if (it == forbidden_.end()) return false;
  const Eigen::Vector3d d = direction_B.normalized();
  for (const auto& f : it->second)
    if (f.dot(d) > cos_forbid_) return true;
  return false;
}

}  // namespace declutter::control
