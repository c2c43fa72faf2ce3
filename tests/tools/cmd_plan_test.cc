// `declutter plan` and `declutter validate` end to end: output format and exit codes (house rule 12).

#include <catch2/catch.hpp>

#include "tests/tools/declutter_cli.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/json_reader.h"
#include "common/paths.h"
#include "common/rng.h"
#include "planning/table_problem.h"
#include "planning/table_problem_generator.h"

using namespace declutter;

namespace {

using declutter::testing::Declutter;
using Run = declutter::testing::CliRun;

std::string TempDir() {
  const auto dir = std::filesystem::temp_directory_path() / "declutter_cmd_plan_test";
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace

TEST_CASE("declutter plan prints a sas_plan that declutter validate accepts", "[tools][plan]") {
  const std::string dir = TempDir();
  Rng rng(3);
  WriteTextFile(dir + "/p.pddl", planning::WriteProblemPddl(planning::RandomTableClearingProblem(8, &rng)));
  const std::string domain = DataPath("planning/domains/table_clearing.pddl");
  for (const char* search : {"astar", "gbfs", "anytime"}) {
    const Run r = Declutter("plan " + domain + " " + dir + "/p.pddl --search " + search + " --plan-file " + dir + "/sas_plan");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.find("(grasp o") != std::string::npos);
    CHECK(r.output.find("(general cost)") != std::string::npos);
    const Run v = Declutter("validate " + domain + " " + dir + "/p.pddl " + dir + "/sas_plan");
    INFO(v.output);
    CHECK(v.exit_code == 0);
    CHECK(v.output.find("valid plan:") == 0);
  }
  // A plan missing its last step, and one that claims the wrong cost: exit 7.
  WriteTextFile(dir + "/short_plan", "(grasp o0)\n");
  WriteTextFile(dir + "/p1.pddl",
                "(define (problem y) (:domain table_clearing) (:objects o0 o1 - obj dir1 dir2 dir3 dir4 - direction)\n"
                " (:init (= (total-cost) 0)) (:goal (and (removed o0) (removed o1))) (:metric minimize (total-cost)))\n");
  Run v = Declutter("validate " + domain + " " + dir + "/p1.pddl " + dir + "/short_plan");
  CHECK(v.exit_code == 7);
  CHECK(v.output.find("the goal does not hold") != std::string::npos);
  WriteTextFile(dir + "/lying_plan", "(grasp o0)\n(grasp o1)\n; cost = 1 (general cost)\n");
  v = Declutter("validate " + domain + " " + dir + "/p1.pddl " + dir + "/lying_plan");
  CHECK(v.exit_code == 7);
  CHECK(v.output.find("claims cost 1, its steps cost 2") != std::string::npos);
}

TEST_CASE("declutter plan exit codes: bad input 2, unsolvable 3, time-out 4, no Fast Downward 6", "[tools][plan]") {
  const std::string dir = TempDir();
  const std::string domain = DataPath("planning/domains/table_clearing.pddl");
  WriteTextFile(dir + "/bad.pddl", "(define (problem y) (:domain table_clearing)\n  (:objects o0 - obj)\n  (:init (on o0))\n");
  Run r = Declutter("plan " + domain + " " + dir + "/bad.pddl");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("bad.pddl:1:1: '(' is never closed") != std::string::npos);
  WriteTextFile(dir + "/bad2.pddl", "(define (problem y) (:domain table_clearing) (:objects o0 - obj)\n  (:init (on o0)) (:goal (removed o0)))\n");
  r = Declutter("plan " + domain + " " + dir + "/bad2.pddl");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("bad2.pddl:2:10: arity mismatch: predicate 'on' takes 2 argument(s), got 1") != std::string::npos);
  CHECK(Declutter("plan " + domain).exit_code == 2);
  CHECK(Declutter("plan " + domain + " " + dir + "/bad2.pddl --search dfs").exit_code == 2);

  // Mutual grasp blockers, one on the other: neither can be grasped first or pushed.
  planning::TableClearingProblem stuck;
  stuck.objects = {"o0", "o1"};
  stuck.init = {{"block_grasp", {"o0", "o1"}}, {"block_grasp", {"o1", "o0"}}, {"on", {"o0", "o1"}}};
  stuck.goal_removed = stuck.objects;
  WriteTextFile(dir + "/stuck.pddl", planning::WriteProblemPddl(stuck));
  r = Declutter("plan " + domain + " " + dir + "/stuck.pddl");
  CHECK(r.exit_code == 3);
  CHECK(r.output.find("unsolvable") != std::string::npos);

  Rng rng(5);
  WriteTextFile(dir + "/big.pddl", planning::WriteProblemPddl(planning::RandomTableClearingProblem(40, &rng)));
  r = Declutter("plan " + domain + " " + dir + "/big.pddl --search ucs --time-limit 0.001");
  CHECK(r.exit_code == 4);
  CHECK(r.output.find("timeout") != std::string::npos);

  r = Declutter("plan " + domain + " " + dir + "/stuck.pddl --planner fast-downward --fd /nonexistent/fast-downward.py");
  CHECK(r.exit_code == 6);
  CHECK(r.output.find("Fast Downward not found at '/nonexistent/fast-downward.py'") != std::string::npos);
  CHECK(Declutter("plan --help").output.find("exit codes:") != std::string::npos);
  CHECK(Declutter("validate --help").exit_code == 0);
}
