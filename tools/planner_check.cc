#include "tools/planner_check.h"

#include "pddl/fast_downward.h"
#include "pddl/planner.h"

namespace declutter::tools {

std::string MissingPlannerMessage(const std::string& planner, const std::string& fd_path) {
  if (planner != "fast-downward" || !pddl::FindFastDownward(fd_path).empty()) return "";
  pddl::FastDownwardConfig c;
  c.program = fd_path;
  pddl::PlanningInput none;
  // Solve() says where it looked before it reads any input.
  return pddl::FastDownwardPlanner(c).Solve(none, pddl::SearchLimits{}).message;
}

}  // namespace declutter::tools
