// libFuzzer harness: the PDDL parser and grounder. An input is a problem of the table-clearing domain
// (planning/domains/table_clearing.pddl), or a domain and a problem separated by a line
// ";;; problem". Parsed tasks are grounded (with limits small enough for a fuzzer) and written in
// the expanded encoding Fast Downward reads, which must parse again.
// Seeds: planning/domains/, fuzz/seeds/pddl/ (tools/fuzz.sh pddl).

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "planning/backtracking.h"
#include "pddl/grounder.h"
#include "pddl/parser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace declutter;
  static const std::string table_clearing = planning::TableClearingDomainPddl();
  const std::string text = fuzz::Text(data, size);
  const std::string marker = "\n;;; problem\n";
  const auto split = text.find(marker);
  const std::string domain_text = split == std::string::npos ? table_clearing : text.substr(0, split);
  const std::string problem_text = split == std::string::npos ? text : text.substr(split + marker.size());
  fuzz::ExpectAcceptOrBadInput("pddl", [&] {
    const pddl::PddlDomain domain = pddl::ParseDomain(domain_text, "domain.pddl");
    const pddl::PddlProblem problem = pddl::ParseProblem(problem_text, "problem.pddl", domain);
    pddl::GroundingLimits limits;
    limits.max_operators = 20000;
    limits.max_dnf_terms = 256;
    pddl::Ground(domain, problem, limits);
    if (problem.objects.size() <= 16) {
      const pddl::ExpandedPddl expanded = pddl::WriteExpandedPddl(domain, problem);
      const pddl::PddlDomain d2 = pddl::ParseDomain(expanded.domain, "expanded domain");
      pddl::ParseProblem(expanded.problem, "expanded problem", d2);
    }
  });
  return 0;
}
