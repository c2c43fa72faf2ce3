#include "control/step_record.h"

#include <algorithm>
#include <cmath>

#include "common/json_reader.h"

namespace declutter::control {

std::string FactText(const planning::Fact& f) {
  std::string text = "(" + f.atom.predicate;
  for (const auto& a : f.atom.args) text += " " + a;
  return text + ")";
}

nlohmann::json FactsJson(const planning::SymbolicState& state) {
  nlohmann::json facts = nlohmann::json::array();
  for (const auto& f : state.facts) facts.push_back({{"fact", FactText(f)}, {"reason", f.reason}});
  return facts;
}

nlohmann::json GeometryJson(const planning::SymbolicState& state) {
  nlohmann::json geometry = nlohmann::json::array();
  for (const auto& so : state.objects) {
    const auto& g = so.geometry;
    const Eigen::Vector3d x_G = g.grasp.X_BG.linear().col(0);
    nlohmann::json pushes = nlohmann::json::array();
    for (const auto& p : g.push) pushes.push_back({{"length_m", p.length_m}, {"cost", p.cost}, {"off_table", p.off_table}});
    geometry.push_back({{"object", so.name},
                        {"extents_m", ToJson(g.frame.extents_m)},
                        {"top_m", g.frame.top_height_m},
                        {"graspable", g.grasp.graspable},
                        {"grasp_reason", g.grasp.reason},
                        {"grasp_position_m", ToJson(Eigen::Vector3d(g.grasp.X_BG.translation()))},
                        {"grasp_closing_yaw_rad", std::atan2(x_G.y(), x_G.x())},
                        {"pushes", pushes}});
  }
  return geometry;
}

nlohmann::json NoPlanReasons(const planning::SymbolicState& state, const planning::BacktrackingResult& plan) {
  nlohmann::json reasons = nlohmann::json::array();
  for (const auto& so : state.objects) {
    nlohmann::json why = {{"object", so.name}};
    if (!so.geometry.grasp.graspable) why["grasp"] = "not graspable: " + so.geometry.grasp.reason;
    if (std::find(plan.dropped_objects.begin(), plan.dropped_objects.end(), so.name) != plan.dropped_objects.end())
      why["unreachable"] = "every action infeasible";
    nlohmann::json blocked = nlohmann::json::array();
    for (const auto& f : state.facts)
      if (f.atom.args.size() >= 2 && f.atom.args[1] == so.name && f.atom.args[0] != so.name) blocked.push_back(FactText(f));
    if (!blocked.empty()) why["blocked_by"] = blocked;
    reasons.push_back(why);
  }
  return reasons;
}

}  // namespace declutter::control
