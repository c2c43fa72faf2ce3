#include "planning/table_problem.h"

#include <sstream>

namespace declutter::planning {

std::string WriteProblemPddl(const TableClearingProblem& p) {
  std::ostringstream os;
  os << "(define (problem " << p.name << ")\n  (:domain table_clearing)\n  (:objects";
  for (const auto& o : p.objects) os << " " << o;
  if (!p.objects.empty()) os << " - obj";  // an empty table has no objects (and "(:objects - obj" is malformed)
  os << "\n   ";
  for (const auto& d : DirectionNames()) os << " " << d;
  os << " - direction)\n  (:init\n";
  for (const auto& a : p.init) {
    os << "    (" << a.predicate;
    for (const auto& x : a.args) os << " " << x;
    os << ")\n";
  }
  for (const auto& o : p.objects) {
    for (const auto& d : DirectionNames()) {
      const auto it = p.push_cost.find({o, d});
      os << "    (= (push-cost " << o << " " << d << ") " << (it == p.push_cost.end() ? 1 : it->second) << ")\n";
    }
  }
  os << "    (= (total-cost) 0))\n  (:goal (and";
  for (const auto& o : p.goal_removed) os << " (removed " << o << ")";
  os << "))\n  (:metric minimize (total-cost)))\n";
  return os.str();
}

}  // namespace declutter::planning
