// libFuzzer harness: the plan reader (sas_plan text) and the plan validator. An input is a plan for a
// fixed three-object table-clearing problem, or a problem and a plan separated by a line ";;; plan".
// Seeds: fuzz/seeds/plan/ (tools/fuzz.sh plan).

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "planning/backtracking.h"
#include "pddl/parser.h"
#include "pddl/plan.h"

namespace {
// Three objects: o1 on o0, o2 blocking o0's grasp and its push in dir1.
constexpr const char* kProblem = R"((define (problem fuzz) (:domain table_clearing)
  (:objects o0 o1 o2 - obj dir1 dir2 dir3 dir4 - direction)
  (:init (on o1 o0) (block_grasp o2 o0) (block_dir o2 o0 dir1) (= (total-cost) 0)
         (= (push-cost o0 dir1) 3) (= (push-cost o0 dir2) 4) (= (push-cost o0 dir3) 5) (= (push-cost o0 dir4) 6) (= (push-cost o1 dir1) 4) (= (push-cost o1 dir2) 5) (= (push-cost o1 dir3) 6) (= (push-cost o1 dir4) 7) (= (push-cost o2 dir1) 5) (= (push-cost o2 dir2) 6) (= (push-cost o2 dir3) 7) (= (push-cost o2 dir4) 8))
  (:goal (and (removed o0) (removed o1) (removed o2)))
  (:metric minimize (total-cost))))";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace declutter;
  static const pddl::PddlDomain domain = pddl::ParseDomain(planning::TableClearingDomainPddl(), "domain");
  static const pddl::PddlProblem fixed = pddl::ParseProblem(kProblem, "problem", domain);
  const std::string text = fuzz::Text(data, size);
  const std::string marker = "\n;;; plan\n";
  const auto split = text.find(marker);
  fuzz::ExpectAcceptOrBadInput("plan", [&] {
    const pddl::ParsedPlan plan =
        pddl::ParseSasPlan(split == std::string::npos ? text : text.substr(split + marker.size()), "sas_plan");
    if (split == std::string::npos) {
      pddl::ValidatePlan(domain, fixed, plan.steps);
    } else {
      const pddl::PddlProblem problem = pddl::ParseProblem(text.substr(0, split), "problem.pddl", domain);
      pddl::ValidatePlan(domain, problem, plan.steps);
    }
  });
  return 0;
}
