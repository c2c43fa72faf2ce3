#include "pddl/plan.h"

#include <cctype>
#include <functional>
#include <set>
#include <sstream>

#include "common/error.h"

namespace declutter::pddl {

std::string WriteSasPlan(const std::vector<PlanStep>& steps, long long cost, bool unit_cost) {
  std::ostringstream os;
  for (const auto& s : steps) os << s.Text() << "\n";
  os << "; cost = " << cost << (unit_cost ? " (unit cost)" : " (general cost)") << "\n";
  return os.str();
}

ParsedPlan ParseSasPlan(const std::string& text, const std::string& file) {
  ParsedPlan plan;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    auto fail = [&](std::size_t col, const std::string& m) {
      throw BadInput(file + ":" + std::to_string(n) + ":" + std::to_string(col + 1) + ": " + m);
    };
    std::size_t i = 0;
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i == line.size()) continue;
    if (line[i] == ';') {
      const std::size_t c = line.find("cost =", i);
      if (c != std::string::npos) {
        std::size_t k = c + 6;
        while (k < line.size() && line[k] == ' ') ++k;
        std::size_t e = k;
        while (e < line.size() && std::isdigit(static_cast<unsigned char>(line[e]))) ++e;
        if (e == k) fail(k, "expected an integer after 'cost ='");
        if (e - k > 18) fail(k, "cost " + line.substr(k, e - k) + " is too large");  // std::stoll would throw out_of_range
        plan.cost = std::stoll(line.substr(k, e - k));
      }
      continue;
    }
    if (line[i] != '(') fail(i, "expected '(action args...)' or a ';' comment");
    const std::size_t close = line.find(')', i);
    if (close == std::string::npos) fail(line.size(), "expected ')' to close the step");
    for (std::size_t k = close + 1; k < line.size(); ++k) {
      if (line[k] == ';') break;
      if (!std::isspace(static_cast<unsigned char>(line[k]))) fail(k, "expected end of line after ')'");
    }
    std::istringstream words(line.substr(i + 1, close - i - 1));
    PlanStep step;
    std::string w;
    while (words >> w) {
      for (auto& ch : w) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (step.action.empty()) {
        step.action = w;
      } else {
        step.args.push_back(w);
      }
    }
    if (step.action.empty()) fail(i + 1, "expected an action name");
    plan.steps.push_back(std::move(step));
  }
  return plan;
}

namespace {

/// The lifted semantics over a set of ground atoms.
class LiftedSimulator {
 public:
  LiftedSimulator(const PddlDomain& d, const PddlProblem& p) : d_(d), p_(p), state_(p.init.begin(), p.init.end()) {}

  bool Holds(const PddlFormula& f, std::vector<int>* b) const {
    switch (f.kind) {
      case FormulaKind::kTrue: return true;
      case FormulaKind::kAtom: return state_.count(Ground(f.atom, *b)) > 0;
      case FormulaKind::kEquals: return Obj(f.atom.args[0], *b) == Obj(f.atom.args[1], *b);
      case FormulaKind::kNot: return !Holds(f.children[0], b);
      case FormulaKind::kAnd:
        for (const auto& c : f.children)
          if (!Holds(c, b)) return false;
        return true;
      case FormulaKind::kOr:
        for (const auto& c : f.children)
          if (Holds(c, b)) return true;
        return false;
      case FormulaKind::kImply: return !Holds(f.children[0], b) || Holds(f.children[1], b);
      case FormulaKind::kExists:
      case FormulaKind::kForall: {
        const bool forall = f.kind == FormulaKind::kForall;
        bool result = forall;
        Enumerate(f.vars, 0, b, [&] {
          if (result != forall) return;  // decided
          const bool v = Holds(f.children[0], b);
          if (forall && !v) result = false;
          if (!forall && v) result = true;
        });
        return result;
      }
    }
    return false;
  }

  /// Collects the effect's adds and deletes (conditions on the current state) and its cost.
  void Collect(const PddlEffect& e, std::vector<int>* b, std::vector<PddlGroundAtom>* adds, std::vector<PddlGroundAtom>* dels,
               long long* cost, std::string* error) const {
    switch (e.kind) {
      case EffectKind::kAnd:
        for (const auto& c : e.children) Collect(c, b, adds, dels, cost, error);
        return;
      case EffectKind::kAdd: adds->push_back(Ground(e.atom, *b)); return;
      case EffectKind::kDelete: dels->push_back(Ground(e.atom, *b)); return;
      case EffectKind::kForall: Enumerate(e.vars, 0, b, [&] { Collect(e.children[0], b, adds, dels, cost, error); }); return;
      case EffectKind::kWhen:
        if (Holds(e.condition, b)) Collect(e.children[0], b, adds, dels, cost, error);
        return;
      case EffectKind::kIncrease: {
        if (e.cost.function < 0) {
          *cost += e.cost.constant;
          return;
        }
        std::vector<int> args;
        for (const auto& t : e.cost.args) args.push_back(Obj(t, *b));
        const auto it = p_.function_values.find({e.cost.function, args});
        if (it == p_.function_values.end()) {
          *error = "no value for function '" + d_.functions[e.cost.function].name + "'";
          return;
        }
        *cost += it->second;
        return;
      }
    }
  }

  void Apply(const std::vector<PddlGroundAtom>& adds, const std::vector<PddlGroundAtom>& dels) {
    for (const auto& a : dels) state_.erase(a);
    for (const auto& a : adds) state_.insert(a);
  }

 private:
  int Obj(const PddlTerm& t, const std::vector<int>& b) const { return t.object >= 0 ? t.object : b[t.var]; }
  PddlGroundAtom Ground(const PddlAtom& a, const std::vector<int>& b) const {
    PddlGroundAtom g;
    g.predicate = a.predicate;
    for (const auto& t : a.args) g.args.push_back(Obj(t, b));
    return g;
  }
  void Enumerate(const std::vector<PddlVariable>& vars, std::size_t k, std::vector<int>* b, const std::function<void()>& f) const {
    if (k == vars.size()) {
      f();
      return;
    }
    for (std::size_t o = 0; o < p_.objects.size(); ++o) {
      if (!d_.IsSubtype(p_.objects[o].second, vars[k].type)) continue;
      (*b)[vars[k].slot] = static_cast<int>(o);
      Enumerate(vars, k + 1, b, f);
    }
  }

  const PddlDomain& d_;
  const PddlProblem& p_;
  std::set<PddlGroundAtom> state_;
};

}  // namespace

PlanValidation ValidatePlan(const PddlDomain& d, const PddlProblem& p, const std::vector<PlanStep>& steps) {
  PlanValidation v;
  LiftedSimulator sim(d, p);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PlanStep& s = steps[i];
    auto fail = [&](const std::string& m) {
      v.failed_step = static_cast<int>(i);
      v.error = "step " + std::to_string(i + 1) + " " + s.Text() + ": " + m;
      return v;
    };
    const int ai = d.ActionIndex(s.action);
    if (ai < 0) return fail("unknown action '" + s.action + "'");
    const PddlAction& a = d.actions[ai];
    if (s.args.size() != a.params.size())
      return fail("takes " + std::to_string(a.params.size()) + " argument(s), got " + std::to_string(s.args.size()));
    std::vector<int> b(a.num_slots, -1);
    for (std::size_t k = 0; k < s.args.size(); ++k) {
      const int o = p.ObjectIndex(s.args[k]);
      if (o < 0) return fail("unknown object '" + s.args[k] + "'");
      if (!d.IsSubtype(p.objects[o].second, a.params[k].type))
        return fail("'" + s.args[k] + "' is not of type '" + d.types[a.params[k].type] + "'");
      b[a.params[k].slot] = o;
    }
    if (!sim.Holds(a.precondition, &b)) return fail("precondition does not hold");
    std::vector<PddlGroundAtom> adds, dels;
    long long cost = 0;
    std::string error;
    sim.Collect(a.effect, &b, &adds, &dels, &cost, &error);
    if (!error.empty()) return fail(error);
    v.cost += p.minimize_total_cost ? cost : 1;
    sim.Apply(adds, dels);
  }
  std::vector<int> gb(p.goal_num_slots, -1);
  if (!sim.Holds(p.goal, &gb)) {
    v.error = "the goal does not hold after the last step";
    return v;
  }
  v.valid = true;
  return v;
}

}  // namespace declutter::pddl
