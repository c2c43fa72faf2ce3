#include "tools/planner_check.h"

#include "planning/fast_downward.h"
#include "planning/search_planner.h"

namespace declutter::tools {

std::string MissingPlannerMessage(const std::string& planner, const std::string& fd_path) {
  if (planner != "fast-downward" || !planning::FindFastDownward(fd_path).empty()) return "";
  planning::FastDownwardConfig c;
  c.program = fd_path;
  planning::PlanningInput none;
  // Solve() says where it looked before it reads any input.
  return planning::FastDownwardPlanner(c).Solve(none, planning::SearchLimits{}).message;
}

}  // namespace declutter::tools
