// `declutter bench planner`: the built-in planner on seeded random table-clearing problems.

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/rng.h"
#include "common/stats.h"
#include "planning/backtracking.h"
#include "pddl/parser.h"
#include "pddl/plan.h"
#include "pddl/planner.h"
#include "planning/table_problem_generator.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench planner [--sizes LIST] [--problems N] [--seed S] [--time-limit S]\n"
    "                               [--satisficing gbfs|wastar|anytime] [--improve-x X]\n"
    "                               [--write-problems DIR]\n\n"
    "Runs the built-in planner on seeded random table-clearing problems (planning/table_problem_generator.h)\n"
    "and prints, per problem size: the time to an optimal plan (A* with LM-cut) and to a satisficing plan\n"
    "(the default satisficing search: GBFS with h^FF, then restarting weighted A* within an evaluation\n"
    "budget) -- median, p10, p90, max, each the whole call (parse, ground, search) on one core -- the\n"
    "expansions, the search memory, the satisficing cost relative to the optimum, and the cost of the\n"
    "satisficing search's first plan (GBFS alone) relative to the optimum. Every plan is checked by the\n"
    "validator.\n\n"
    "targets: optimal 20 objects <= 50 ms median and none over 1 s; satisficing 50 objects <= 200 ms\n"
    "         median; satisficing cost within 10% of the optimum where it is known.\n\n"
    "options:\n"
    "  --sizes LIST        comma-separated object counts (default 5,10,20,30,50)\n"
    "  --problems N        problems per size (default 20)\n"
    "  --seed S            seed of the problem generator (default 1)\n"
    "  --time-limit S      per planning call (default 10)\n"
    "  --satisficing P     the satisficing planner: gbfs (default), wastar (weighted A*, w = 2, h^FF)\n"
    "                      or anytime\n"
    "  --improve-x X       gbfs: the improvement phase's evaluation budget as a multiple of the first\n"
    "                      search's evaluations (SearchLimits::improve_evaluations_x, default 4; 0: GBFS\n"
    "                      alone)\n"
    "  --write-problems D  also write every problem as D/random_<n>_<k>.pddl\n\n"
    "example:\n"
    "  declutter bench planner --sizes 20 --problems 50\n";

std::vector<int> ParseSizes(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      const int n = std::stoi(item);
      if (n < 1 || n > 200) throw BadInput("");
      out.push_back(n);
    } catch (const std::exception&) {
      throw BadInput("declutter bench planner: --sizes: expected object counts in 1..200, got '" + item + "'");
    }
  }
  if (out.empty()) throw BadInput("declutter bench planner: --sizes is empty");
  return out;
}

int RunBenchPlanner(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"sizes"}, {"problems"}, {"seed"}, {"time-limit"}, {"write-problems"}, {"satisficing"}, {"improve-x"}}, "bench planner");
  args.RequirePositional(0, "no positional arguments");
  const std::vector<int> sizes = ParseSizes(args.Str("sizes", "5,10,20,30,50"));
  const int problems = static_cast<int>(args.IntInRange("problems", 20, 1, 100000));
  const std::uint64_t seed = args.Seed("seed", 1);
  pddl::SearchLimits limits;
  limits.time_limit_s = args.Double("time-limit", 10.0);
  limits.improve_evaluations_x = args.Double("improve-x", limits.improve_evaluations_x);
  ValidateConfig(limits, "bench planner");
  const std::string out_dir = args.Str("write-problems", "");
  const std::string domain = planning::TableClearingDomainPddl();
  const pddl::PddlDomain parsed_domain = pddl::ParseDomain(domain, "table_clearing.pddl");
  pddl::AstarPlanner astar;
  const std::string sat_name = args.Choice("satisficing", "gbfs", {"gbfs", "wastar", "anytime"});
  auto gbfs = pddl::MakePlanner(sat_name);

  std::printf("declutter bench planner: %d problems per size, seed %llu, time limit %.1f s per call\n", problems,
              static_cast<unsigned long long>(seed), limits.time_limit_s);
  const std::string sat_title =
      sat_name == "gbfs" ? "GBFS+h^FF, then rWA*" : sat_name == "wastar" ? "wA* (w=2) + h^FF" : "anytime";
  std::printf("%5s | %-44s | %-30s | %-28s | %-20s | %s\n", "", "A* + LM-cut (optimal), ms", "expansions / memory",
              (sat_title + ", ms").c_str(), "cost / optimum", "1st plan / opt.");
  std::printf("%5s | %7s %7s %7s %7s %6s %6s | %9s %9s %9s | %7s %7s %7s %4s | %6s %6s %6s | %6s %6s\n", "objs", "median",
              "p10", "p90", "max", "solved", "fail", "exp.med", "exp.max", "KiB.med", "median", "p90", "max", "fail",
              "mean", "max", "<=1.1", "mean", "max");
  bool invalid = false;
  for (int n : sizes) {
    Rng rng(seed * 1000003ull + static_cast<std::uint64_t>(n));
    std::vector<double> t_opt, t_sat, exp_opt, mem_opt, ratio, first_ratio;
    int opt_fail = 0, sat_fail = 0, within = 0, unsolvable = 0;
    for (int k = 0; k < problems; ++k) {
      const planning::TableClearingProblem prob = planning::RandomTableClearingProblem(n, &rng);
      pddl::PlanningInput in;
      in.domain_text = domain;
      in.domain_file = "table_clearing.pddl";
      in.problem_text = planning::WriteProblemPddl(prob);
      in.problem_file = "random_" + std::to_string(n) + "_" + std::to_string(k) + ".pddl";
      if (!out_dir.empty()) WriteTextFile(out_dir + "/" + in.problem_file, in.problem_text);
      const pddl::PddlProblem parsed = pddl::ParseProblem(in.problem_text, in.problem_file, parsed_domain);
      const pddl::PlanResult a = astar.Solve(in, limits);
      const pddl::PlanResult g = gbfs->Solve(in, limits);
      auto check = [&](const pddl::PlanResult& r, const char* who) {
        if (r.status != pddl::PlanStatus::kSolved) return;
        const auto v = pddl::ValidatePlan(parsed_domain, parsed, r.steps);
        if (!v.valid || v.cost != r.cost) {
          std::printf("INVALID %s plan on %s: %s\n", who, in.problem_file.c_str(), v.error.c_str());
          invalid = true;
        }
      };
      check(a, "A*");
      check(g, sat_name.c_str());
      if (a.status == pddl::PlanStatus::kUnsolvable && g.status == pddl::PlanStatus::kUnsolvable) {
        ++unsolvable;
        continue;
      }
      if (a.status == pddl::PlanStatus::kSolved) {
        t_opt.push_back(a.total_time_s * 1e3);
        exp_opt.push_back(static_cast<double>(a.stats.expansions));
        mem_opt.push_back(a.stats.peak_memory_bytes / 1024.0);
      } else {
        ++opt_fail;
      }
      if (g.status == pddl::PlanStatus::kSolved) {
        t_sat.push_back(g.total_time_s * 1e3);
      } else {
        ++sat_fail;
      }
      if (a.status == pddl::PlanStatus::kSolved && g.status == pddl::PlanStatus::kSolved && a.cost > 0) {
        const double q = static_cast<double>(g.cost) / static_cast<double>(a.cost);
        ratio.push_back(q);
        within += q <= 1.1 + 1e-9 ? 1 : 0;
        const long long first = g.improvements.empty() ? g.cost : g.improvements.front().second;
        first_ratio.push_back(static_cast<double>(first) / static_cast<double>(a.cost));
      }
    }
    const Summary so = Summarize(t_opt), ss = Summarize(t_sat), se = Summarize(exp_opt), sm = Summarize(mem_opt),
                  sr = Summarize(ratio), sf = Summarize(first_ratio);
    std::printf("%5d | %7.2f %7.2f %7.2f %7.1f %6zu %6d | %9.0f %9.0f %9.0f | %7.2f %7.2f %7.1f %4d | %6.3f %6.3f %3d/%-3zu | %6.3f %6.3f",
                n, so.median, so.p10, so.p90, so.max, so.count, opt_fail, se.median, se.max, sm.median, ss.median, ss.p90,
                ss.max, sat_fail, sr.mean, sr.max, within, sr.count, sf.mean, sf.max);
    if (unsolvable) std::printf("  (%d unsolvable)", unsolvable);
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("targets: optimal 20 objects median <= 50 ms, max <= 1000 ms; satisficing 50 objects median <= 200 ms; "
              "satisficing cost <= 1.1 x optimum\n");
  return invalid ? static_cast<int>(ExitCode::kMismatch) : 0;
}

const bool kRegistered = RegisterBench({"planner", "built-in planner on random table-clearing problems", kHelp, &RunBenchPlanner});

}  // namespace
}  // namespace declutter::tools
