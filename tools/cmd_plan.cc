// `declutter plan` and `declutter validate`: the PDDL planners and the plan validator on files.

#include <cstdio>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/json_reader.h"
#include "pddl/fast_downward.h"
#include "pddl/parser.h"
#include "pddl/plan.h"
#include "pddl/planner.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

using pddl::PlanStatus;

constexpr const char* kPlanHelp =
    "usage: declutter plan DOMAIN PROBLEM [--search astar|gbfs|wastar|anytime] [--planner builtin|fast-downward]\n"
    "                      [--time-limit S] [--memory-limit MB] [--plan-file F] [--fast-downward PATH]\n\n"
    "Solves a PDDL task and prints the plan in Fast Downward's sas_plan format (one '(action args)' line\n"
    "per step, then '; cost = N (general cost)'), followed by a summary on stderr.\n\n"
    "options:\n"
    "  --search S        astar (optimal, A* with LM-cut; default), gbfs (greedy best-first with h^FF),\n"
    "                    anytime (gbfs, then bounded weighted A* down to w = 1; optimal if it finishes),\n"
    "                    wastar (weighted A*, f = g + 2 h^FF: satisficing but cost-aware), also\n"
    "                    astar-hmax (A* with h^max) and ucs (uniform-cost, no heuristic)\n"
    "  --planner P       builtin (default) or fast-downward (runs fast-downward.py: astar -> --search\n"
    "                    astar(lmcut()) on an encoding with quantifiers expanded (no axioms, which LM-cut\n"
    "                    refuses), gbfs -> --alias lama-first, anytime -> --alias seq-sat-lama-2011)\n"
    "  --time-limit S    wall-clock limit in seconds (default 60)\n"
    "  --memory-limit MB limit on the search's memory in MiB (default 2048; built-in planner)\n"
    "  --plan-file F     also write the plan to F\n"
    "  --fast-downward PATH  the fast-downward.py to run (default: $DECLUTTER_FAST_DOWNWARD, then\n"
    "                    fast-downward.py or fast-downward on PATH; --fd PATH is the same)\n\n"
    "exit codes: 0 solved, 2 bad input (PDDL errors are reported as file:line:column), 3 proven\n"
    "            unsolvable (or no plan from an incomplete search), 4 time or memory limit reached,\n"
    "            6 Fast Downward not installed, 1 planner failure\n\n"
    "examples:\n"
    "  declutter plan planning/domains/table_clearing.pddl problem.pddl\n"
    "  declutter plan domain.pddl problem.pddl --search gbfs --time-limit 5 --plan-file sas_plan\n"
    "  declutter plan domain.pddl problem.pddl --planner fast-downward --fast-downward ~/downward/fast-downward.py\n";

constexpr const char* kValidateHelp =
    "usage: declutter validate DOMAIN PROBLEM PLAN\n\n"
    "Checks a plan in sas_plan format independently of the planners: applies every step on the lifted\n"
    "semantics of the domain, checks every precondition and the goal, and recomputes the cost (which\n"
    "must equal the plan's '; cost = N' line when there is one).\n\n"
    "exit codes: 0 valid, 7 invalid plan (the failing step and why on stderr), 2 bad input\n\n"
    "example:\n"
    "  declutter validate planning/domains/table_clearing.pddl problem.pddl sas_plan\n";

int ExitFor(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved: return static_cast<int>(ExitCode::kOk);
    case PlanStatus::kUnsolvable: return static_cast<int>(ExitCode::kNoPlan);
    case PlanStatus::kTimeout:
    case PlanStatus::kOutOfMemory: return static_cast<int>(ExitCode::kTimeout);
    case PlanStatus::kInvalidInput:
    case PlanStatus::kUnsupported: return static_cast<int>(ExitCode::kBadInput);
    case PlanStatus::kUnavailable: return static_cast<int>(ExitCode::kUnavailable);
    case PlanStatus::kFailed: return static_cast<int>(ExitCode::kInternalError);
  }
  return static_cast<int>(ExitCode::kInternalError);
}

int RunPlan(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"search"}, {"planner"}, {"time-limit"}, {"memory-limit"}, {"plan-file"}, {"fd"}, {"fast-downward"}}, "plan");
  args.RequirePositional(2, "DOMAIN PROBLEM");
  const std::string search = args.Choice("search", "astar", {"astar", "gbfs", "wastar", "anytime", "astar-hmax", "ucs"});
  const std::string backend = args.Choice("planner", "builtin", {"builtin", "fast-downward"});
  pddl::SearchLimits limits;
  limits.time_limit_s = args.Double("time-limit", 60.0);
  limits.memory_limit_mb = static_cast<std::size_t>(args.IntInRange("memory-limit", 2048, 1, 1 << 20));
  if (!(limits.time_limit_s > 0)) throw BadInput("declutter plan: --time-limit must be > 0");
  std::unique_ptr<pddl::Planner> planner;
  if (backend == "builtin") {
    planner = pddl::MakePlanner(search);
  } else {
    if (search != "astar" && search != "gbfs" && search != "anytime")
      throw BadInput("declutter plan: --planner fast-downward takes --search astar, gbfs or anytime");
    if (args.Has("fd") && args.Has("fast-downward"))
      throw BadInput("declutter plan: --fd is another name for --fast-downward: give one of them");
    planner = pddl::MakePlanner(pddl::PlannerName(backend, search), args.Str("fast-downward", args.Str("fd", "")));
  }
  pddl::PlanningInput in;
  in.domain_file = args.positional()[0];
  in.problem_file = args.positional()[1];
  in.domain_text = ReadTextFile(in.domain_file);
  in.problem_text = ReadTextFile(in.problem_file);
  const pddl::PlanResult r = planner->Solve(in, limits);
  if (r.status != PlanStatus::kSolved) {
    std::fprintf(stderr, "declutter plan: %s (%s)\n%s\n", pddl::ToString(r.status), planner->Name().c_str(),
                 r.message.c_str());
    return ExitFor(r.status);
  }
  bool unit_cost = false;
  {
    const auto d = pddl::ParseDomain(in.domain_text, in.domain_file);
    unit_cost = !pddl::ParseProblem(in.problem_text, in.problem_file, d).minimize_total_cost;
  }
  const std::string text = pddl::WriteSasPlan(r.steps, r.cost, unit_cost);
  std::fputs(text.c_str(), stdout);
  if (args.Has("plan-file")) WriteTextFile(args.Str("plan-file", ""), text);
  std::fprintf(stderr, "%s: %zu steps, cost %lld%s, %.3f s, %lld expansions, %lld evaluations, %.1f MiB\n",
               planner->Name().c_str(), r.steps.size(), r.cost, r.proven_optimal ? " (optimal)" : "", r.total_time_s,
               r.stats.expansions, r.stats.evaluations, r.stats.peak_memory_bytes / 1048576.0);
  return 0;
}

int RunValidate(const std::vector<std::string>& tokens) {
  Args args(tokens, {}, "validate");
  args.RequirePositional(3, "DOMAIN PROBLEM PLAN");
  const auto& pos = args.positional();
  const pddl::PddlDomain d = pddl::ParseDomain(ReadTextFile(pos[0]), pos[0]);
  const pddl::PddlProblem p = pddl::ParseProblem(ReadTextFile(pos[1]), pos[1], d);
  const pddl::ParsedPlan plan = pddl::ParseSasPlan(ReadTextFile(pos[2]), pos[2]);
  const pddl::PlanValidation v = pddl::ValidatePlan(d, p, plan.steps);
  if (!v.valid) {
    std::fprintf(stderr, "declutter validate: invalid plan: %s\n", v.error.c_str());
    return static_cast<int>(ExitCode::kMismatch);
  }
  if (plan.cost && *plan.cost != v.cost) {
    std::fprintf(stderr, "declutter validate: invalid plan: it claims cost %lld, its steps cost %lld\n", *plan.cost, v.cost);
    return static_cast<int>(ExitCode::kMismatch);
  }
  std::printf("valid plan: %zu steps, cost %lld\n", plan.steps.size(), v.cost);
  return 0;
}

const bool kPlanRegistered = RegisterCommand({"plan", "solve a PDDL task (built-in planner or Fast Downward)", kPlanHelp, &RunPlan});
const bool kValidateRegistered =
    RegisterCommand({"validate", "check a plan against a PDDL domain and problem", kValidateHelp, &RunValidate});

}  // namespace
}  // namespace declutter::tools
