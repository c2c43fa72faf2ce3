// Fast Downward's contract, end to end, against tests/pddl/fast_downward_standin.py: a stand-in
// that behaves like Fast Downward's driver (its arguments, sas_plan files, exit codes) and plans
// with `declutter plan` on the files it is given. Fast Downward itself is not packaged for Debian;
// where it is installed, tests/planning/fast_downward_test.cc runs the real one.

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/paths.h"
#include "common/rng.h"
#include "pddl/fast_downward.h"
#include "pddl/parser.h"
#include "pddl/plan.h"
#include "pddl/planner.h"
#include "planning/backtracking.h"
#include "planning/table_problem.h"
#include "planning/table_problem_generator.h"
#include "tests/tools/declutter_cli.h"

using namespace declutter;
using namespace declutter::pddl;
using declutter::planning::RandomTableClearingProblem;
using declutter::planning::TableClearingDomainPddl;
using declutter::planning::WriteProblemPddl;
using declutter::testing::Declutter;
using declutter::testing::Slurp;
using declutter::testing::Tmp;

namespace {

std::string StandIn() { return DataPath("tests/pddl/fast_downward_standin.py"); }

/// Sets an environment variable for the lifetime of the object (restores the old value).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) ::setenv(name_, old_.c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

PlanningInput RandomInput(int objects, std::uint64_t seed) {
  Rng rng(seed);
  PlanningInput in;
  in.domain_text = TableClearingDomainPddl();
  in.problem_text = WriteProblemPddl(RandomTableClearingProblem(objects, &rng));
  return in;
}

PlanResult SolveWith(FastDownwardMode mode, const PlanningInput& in) {
  FastDownwardConfig c;
  c.program = StandIn();
  c.mode = mode;
  SearchLimits limits;
  limits.time_limit_s = 60;
  return FastDownwardPlanner(c).Solve(in, limits);
}

}  // namespace

TEST_CASE("the Fast Downward stand-in follows the driver's contract", "[tools][fast_downward]") {
  const ScopedEnv planner("DECLUTTER_FD_STANDIN_PLANNER", std::string(DECLUTTER_BINARY_DIR) + "/declutter");
  const std::string dir = Tmp("fd_standin");
  std::filesystem::create_directories(dir);
  const PlanningInput in = RandomInput(4, 3);
  WriteTextFile(dir + "/domain.pddl", in.domain_text);
  WriteTextFile(dir + "/problem.pddl", in.problem_text);
  auto run = [&](const std::string& args) {
    const std::string cmd = "cd " + dir + " && " + StandIn() + " " + args + " > out.log 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  CHECK(run("--version") == 0);
  CHECK(Slurp(dir + "/out.log") == "24.06+declutter-standin\n");
  // LM-cut refuses the lifted domain: Fast Downward makes axioms of its (not (exists ...)) preconditions.
  CHECK(run("domain.pddl problem.pddl --search 'astar(lmcut())'") == 34);
  CHECK(Slurp(dir + "/out.log").find("does not support axioms") != std::string::npos);
  // lama-first accepts it and writes sas_plan.
  CHECK(run("--plan-file sas_plan --alias lama-first domain.pddl problem.pddl") == 0);
  CHECK(ParseSasPlan(Slurp(dir + "/sas_plan"), "sas_plan").steps.size() >= 4);
  // Usage errors are DRIVER_INPUT_ERROR.
  CHECK(run("--alias lama-first domain.pddl problem.pddl --search 'astar(lmcut())'") == 36);
  CHECK(run("--alias no-such-alias domain.pddl problem.pddl") == 36);
  CHECK(run("--overall-time-limit 5x --alias lama-first domain.pddl problem.pddl") == 36);
  CHECK(run("domain.pddl problem.pddl") == 36);
}

TEST_CASE("FastDownwardPlanner runs the three configurations through the driver's contract", "[tools][fast_downward]") {
  const ScopedEnv planner("DECLUTTER_FD_STANDIN_PLANNER", std::string(DECLUTTER_BINARY_DIR) + "/declutter");
  const std::string log = Tmp("fd_standin_args.log");
  WriteTextFile(log, "");
  const ScopedEnv log_env("DECLUTTER_FD_STANDIN_LOG", log);
  const PddlDomain d = ParseDomain(TableClearingDomainPddl(), "d");
  AstarPlanner astar;
  for (std::uint64_t seed : {1, 2, 3}) {
    const PlanningInput in = RandomInput(6, seed);
    const PddlProblem p = ParseProblem(in.problem_text, "p", d);
    const PlanResult ours = astar.Solve(in, SearchLimits{});
    REQUIRE(ours.status == PlanStatus::kSolved);
    for (auto mode : {FastDownwardMode::kOptimal, FastDownwardMode::kSatisficing, FastDownwardMode::kAnytime}) {
      const PlanResult theirs = SolveWith(mode, in);
      INFO("seed " << seed << ", mode " << static_cast<int>(mode) << ": " << theirs.message);
      REQUIRE(theirs.status == PlanStatus::kSolved);
      const PlanValidation v = ValidatePlan(d, p, theirs.steps);
      CHECK(v.valid);
      CHECK(v.cost == theirs.cost);
      if (mode != FastDownwardMode::kSatisficing) CHECK(theirs.cost == ours.cost);  // anytime ends with A*
      CHECK(theirs.proven_optimal == (mode == FastDownwardMode::kOptimal));
    }
  }
  // The arguments as documented: limits and plan file first, then the configuration.
  const std::string calls = Slurp(log);
  CHECK(calls.find("--plan-file\tsas_plan\t--overall-time-limit\t60s\t--overall-memory-limit\t2048M\tdomain.pddl\tproblem.pddl\t"
                   "--search\tastar(lmcut())\n") != std::string::npos);
  CHECK(calls.find("--alias\tlama-first\tdomain.pddl\tproblem.pddl\n") != std::string::npos);
  CHECK(calls.find("--alias\tseq-sat-lama-2011\tdomain.pddl\tproblem.pddl\n") != std::string::npos);

  FastDownwardConfig c;
  c.program = StandIn();
  const nlohmann::json info = FastDownwardPlanner(c).Describe();
  CHECK(info["backend"] == "fast-downward");
  CHECK(info["program"] == StandIn());
  CHECK(info["version"] == "24.06+declutter-standin");
  CHECK(info["configuration"] == nlohmann::json::array({"--search", "astar(lmcut())"}));
  CHECK(info["encoding"] == "expanded");
  c.mode = FastDownwardMode::kSatisficing;
  CHECK(FastDownwardPlanner(c).Describe()["configuration"] == nlohmann::json::array({"--alias", "lama-first"}));
  CHECK(FastDownwardPlanner(c).Describe()["encoding"] == "lifted");
}

TEST_CASE("FastDownwardPlanner maps each documented exit code of the driver", "[tools][fast_downward]") {
  const ScopedEnv planner("DECLUTTER_FD_STANDIN_PLANNER", std::string(DECLUTTER_BINARY_DIR) + "/declutter");
  const PlanningInput in = RandomInput(4, 7);
  struct Case {
    int code;
    FastDownwardMode mode;
    PlanStatus status;
  };
  const Case cases[] = {
      {0, FastDownwardMode::kOptimal, PlanStatus::kSolved},
      {11, FastDownwardMode::kOptimal, PlanStatus::kUnsolvable},
      {12, FastDownwardMode::kSatisficing, PlanStatus::kUnsolvable},
      {22, FastDownwardMode::kOptimal, PlanStatus::kOutOfMemory},
      {23, FastDownwardMode::kOptimal, PlanStatus::kTimeout},
      {24, FastDownwardMode::kSatisficing, PlanStatus::kTimeout},
      {34, FastDownwardMode::kOptimal, PlanStatus::kUnsupported},
      {35, FastDownwardMode::kOptimal, PlanStatus::kFailed},
      {36, FastDownwardMode::kSatisficing, PlanStatus::kInvalidInput},
      // An anytime configuration stopped by the limit after writing plans: the best one is used.
      {23, FastDownwardMode::kAnytime, PlanStatus::kSolved},
      {2, FastDownwardMode::kAnytime, PlanStatus::kSolved},
  };
  for (const Case& k : cases) {
    const ScopedEnv exit_env("DECLUTTER_FD_STANDIN_EXIT", std::to_string(k.code));
    const PlanResult r = SolveWith(k.mode, in);
    INFO("exit " << k.code << ", mode " << static_cast<int>(k.mode) << ": " << r.message);
    CHECK(r.status == k.status);
    if (r.status == PlanStatus::kSolved) {
      CHECK_FALSE(r.steps.empty());
      CHECK(r.proven_optimal == (k.code == 0 && k.mode == FastDownwardMode::kOptimal));
    } else {
      CHECK(r.message.find("Fast Downward exit code " + std::to_string(k.code) + " (" + FastDownwardExitCodeName(k.code) + ")") == 0);
    }
  }
}

TEST_CASE("declutter plan --planner fast-downward through the stand-in", "[tools][fast_downward]") {
  const std::string dir = Tmp("fd_plan");
  std::filesystem::create_directories(dir);
  const PlanningInput in = RandomInput(5, 11);
  WriteTextFile(dir + "/problem.pddl", in.problem_text);
  const std::string domain = DataPath("planning/domains/table_clearing.pddl");
  const std::string env = "DECLUTTER_FD_STANDIN_PLANNER=" + std::string(DECLUTTER_BINARY_DIR) + "/declutter ";
  auto r = Declutter("plan " + domain + " " + dir + "/problem.pddl --plan-file " + dir + "/builtin_plan");
  REQUIRE(r.exit_code == 0);
  const auto builtin = ParseSasPlan(Slurp(dir + "/builtin_plan"), "builtin_plan");
  // Found through $DECLUTTER_FAST_DOWNWARD ...
  const std::string cmd = "env " + env + "DECLUTTER_FAST_DOWNWARD=" + StandIn() + " " + DECLUTTER_BINARY_DIR + "/declutter plan " +
                          domain + " " + dir + "/problem.pddl --planner fast-downward --plan-file " + dir + "/fd_plan 2>&1";
  CHECK(std::system(cmd.c_str()) == 0);
  const auto fd = ParseSasPlan(Slurp(dir + "/fd_plan"), "fd_plan");
  CHECK(fd.cost == builtin.cost);
  // ... and through --fast-downward; an exit code on demand becomes declutter's.
  r = Declutter("plan " + domain + " " + dir + "/problem.pddl --planner fast-downward --search gbfs --fast-downward " + StandIn());
  CHECK(r.exit_code == 1);  // no DECLUTTER_FD_STANDIN_PLANNER: the driver's critical error (35)
  CHECK(r.output.find("exit code 35 (DRIVER_CRITICAL_ERROR)") != std::string::npos);
  const std::string timeout = "env " + env + "DECLUTTER_FD_STANDIN_EXIT=23 " + DECLUTTER_BINARY_DIR + "/declutter plan " + domain +
                              " " + dir + "/problem.pddl --planner fast-downward --fast-downward " + StandIn() + " > /dev/null 2>&1";
  const int status = std::system(timeout.c_str());
  CHECK(WEXITSTATUS(status) == 4);
  r = Declutter("plan " + domain + " " + dir + "/problem.pddl --planner fast-downward --fast-downward /nonexistent/fd.py");
  CHECK(r.exit_code == 6);
}

TEST_CASE("declutter run --planner fast-downward: an episode planned by the stand-in, exit 6 without one", "[tools][fast_downward]") {
  const std::string out = Tmp("fd_run");
  const std::string env = "DECLUTTER_FD_STANDIN_PLANNER=" + std::string(DECLUTTER_BINARY_DIR) + "/declutter ";
  const std::string cmd = "env " + env + DECLUTTER_BINARY_DIR + "/declutter run --scene " +
                          DataPath("scenes/regression/blocked_pair.json") + " --perception ground-truth --planner fast-downward --fast-downward " + StandIn() + " --out " + out +
                          " > " + out + ".log 2>&1";
  const int status = std::system(cmd.c_str());
  INFO(Slurp(out + ".log"));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  const nlohmann::json record = ParseJson(Slurp(out + "/episode.json"), "episode.json");
  CHECK(record["outcome"] == "cleared");
  CHECK(record["planner"]["backend"] == "fast-downward");
  CHECK(record["planner"]["version"] == "24.06+declutter-standin");
  CHECK(record["planner"]["program"] == StandIn());
  CHECK(record["planner"]["configuration"] == nlohmann::json::array({"--search", "astar(lmcut())"}));
  CHECK(record["planner"]["encoding"] == "expanded");
  CHECK(record["config"]["planner"] == "fast-downward");
  CHECK(record["metrics"]["pushes"] == 1);  // the push that separates the pair, then both grasps
  CHECK(record["metrics"]["grasps"] == 2);

  // No Fast Downward anywhere: exit 6 before anything runs, saying where it looked.
  const std::string none = "env -u DECLUTTER_FAST_DOWNWARD PATH=/usr/bin:/bin " + std::string(DECLUTTER_BINARY_DIR) +
                           "/declutter run --scene " + DataPath("scenes/adjacent_pair.json") + " --planner fast-downward --out " +
                           out + "_none > " + out + "_none.log 2>&1";
  const int none_status = std::system(none.c_str());
  CHECK(WEXITSTATUS(none_status) == 6);
  const std::string message = Slurp(out + "_none.log");
  CHECK(message.find("Fast Downward is not installed") != std::string::npos);
  CHECK(message.find("DECLUTTER_FAST_DOWNWARD") != std::string::npos);
  CHECK(Declutter("run --scene " + DataPath("scenes/adjacent_pair.json") + " --planner fast-downward --fast-downward /nonexistent/fd.py")
            .exit_code == 6);
  CHECK(Declutter("batch --count 1 --out " + out + "_batch --planner fast-downward --fast-downward /nonexistent/fd.py").exit_code == 6);
}
