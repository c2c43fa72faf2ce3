#include "control/episode_metrics.h"

#include <algorithm>

namespace declutter::control {

int LevenshteinDistance(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int substitute = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, substitute});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::vector<Disturbance> FindDisturbances(const std::vector<TrueObject>& before, const std::vector<TrueObject>& after,
                                          ObjectId target, double translation_m, double rotation_rad) {
  std::vector<Disturbance> out;
  for (std::size_t i = 0; i < after.size() && i < before.size(); ++i) {
    if (after[i].id == target || before[i].place != ObjectPlace::kOnTable) continue;
    Disturbance d;
    d.id = after[i].id;
    d.moved_m = (after[i].X_BO.translation() - before[i].X_BO.translation()).norm();
    d.turned_rad = Eigen::AngleAxisd(before[i].X_BO.linear().transpose() * after[i].X_BO.linear()).angle();
    d.toppled = before[i].upright && !after[i].upright;
    if (d.moved_m > translation_m || d.turned_rad > rotation_rad || d.toppled) out.push_back(d);
  }
  return out;
}

}  // namespace declutter::control
