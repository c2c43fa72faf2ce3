#include "pddl/planner.h"

#include <chrono>

#include "common/error.h"
#include "pddl/fast_downward.h"
#include "pddl/parser.h"
#include "pddl/grounder.h"

namespace declutter::pddl {

std::string PlanStep::Text() const {
  std::string s = "(" + action;
  for (const auto& a : args) s += " " + a;
  return s + ")";
}

std::vector<PlanStep> PlanSteps(const GroundTask& task, const Plan& plan) {
  std::vector<PlanStep> steps;
  for (OperatorId id : plan.operators) {
    const GroundOperator& op = task.operators[id.value()];
    PlanStep s;
    s.action = task.action_names[op.action];
    for (int a : op.args) s.args.push_back(task.object_names[a]);
    steps.push_back(std::move(s));
  }
  return steps;
}

PlanResult BuiltinPlanner::Solve(const PlanningInput& input, const SearchLimits& limits) {
  const auto start = std::chrono::steady_clock::now();
  PlanResult result;
  GroundTask task;
  try {
    const PddlDomain d = ParseDomain(input.domain_text, input.domain_file);
    const PddlProblem p = ParseProblem(input.problem_text, input.problem_file, d);
    task = Ground(d, p);
  } catch (const BadInput& e) {
    result.status = PlanStatus::kInvalidInput;
    result.message = e.what();
    return result;
  }
  const double grounding_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  SearchLimits rest = limits;
  rest.time_limit_s = std::max(1e-3, limits.time_limit_s - grounding_s);
  const SearchResult r = Search(task, algorithm_, rest);
  result.status = r.status;
  result.stats = r.stats;
  result.proven_optimal = r.proven_optimal;
  result.improvements = r.improvements;
  if (r.status == PlanStatus::kSolved) {
    result.steps = PlanSteps(task, r.plan);
    result.cost = r.plan.cost;
  } else {
    result.message = std::string("search ended: ") + ToString(r.status);
  }
  result.total_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

const std::vector<std::string>& BuiltinPlannerNames() {
  static const std::vector<std::string> k = {"astar", "astar-hmax", "gbfs", "wastar", "anytime", "ucs"};
  return k;
}

std::string PlannerName(const std::string& backend, const std::string& search) {
  if (backend == "builtin") return search;
  if (backend == "fast-downward") return "fast-downward-" + search;
  throw BadInput("unknown planner backend '" + backend + "' (builtin, fast-downward)");
}

std::unique_ptr<Planner> MakePlanner(const std::string& name, const std::string& fd_path) {
  if (name == "astar") return std::make_unique<AstarPlanner>();
  if (name == "astar-hmax") return std::make_unique<BuiltinPlanner>(SearchAlgorithm::kAstarHmax);
  if (name == "gbfs") return std::make_unique<GbfsPlanner>();
  if (name == "anytime") return std::make_unique<AnytimePlanner>();
  if (name == "wastar") return std::make_unique<BuiltinPlanner>(SearchAlgorithm::kWeightedAstar);
  if (name == "ucs") return std::make_unique<UniformCostPlanner>();
  FastDownwardConfig fd;
  fd.program = fd_path;
  if (name == "fast-downward-astar") fd.mode = FastDownwardMode::kOptimal;
  else if (name == "fast-downward-gbfs") fd.mode = FastDownwardMode::kSatisficing;
  else if (name == "fast-downward-anytime") fd.mode = FastDownwardMode::kAnytime;
  else
    throw BadInput("unknown planner '" + name +
                   "' (astar, astar-hmax, gbfs, wastar, anytime, ucs, fast-downward-astar, fast-downward-gbfs, fast-downward-anytime)");
  return std::make_unique<FastDownwardPlanner>(fd);
}

}  // namespace declutter::pddl
