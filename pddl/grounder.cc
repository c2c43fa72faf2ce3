#include "pddl/grounder.h"

#include <algorithm>
#include <functional>
#include <set>
#include <unordered_map>

#include "common/error.h"

namespace declutter::pddl {

std::string GroundTask::Name(OperatorId id) const {
  const GroundOperator& op = operators[id.value()];
  std::string s = "(" + action_names[op.action];
  for (int a : op.args) s += " " + object_names[a];
  return s + ")";
}

namespace {

struct KeyHash {
  std::size_t operator()(const std::vector<int>& v) const {
    std::size_t h = 1469598103934665603ull;
    for (int x : v) h = (h ^ static_cast<std::size_t>(x + 1)) * 1099511628211ull;
    return h;
  }
};

using Dnf = std::vector<GroundCondition>;  // {} = false, {{}} = true

void SortUnique(std::vector<int>* v) {
  std::sort(v->begin(), v->end());
  v->erase(std::unique(v->begin(), v->end()), v->end());
}

bool Contradicts(const GroundCondition& c) {
  for (int p : c.pos)
    if (std::binary_search(c.neg.begin(), c.neg.end(), p)) return true;
  return false;
}

bool SameCondition(const GroundCondition& a, const GroundCondition& b) { return a.pos == b.pos && a.neg == b.neg; }

class Grounder {
 public:
  Grounder(const PddlDomain& d, const PddlProblem& p, const GroundingLimits& limits) : d_(d), p_(p), limits_(limits) {
    const int nt = static_cast<int>(d.types.size());
    objects_of_type_.resize(nt);
    for (std::size_t o = 0; o < p.objects.size(); ++o)
      for (int t = 0; t < nt; ++t)
        if (d.IsSubtype(p.objects[o].second, t)) objects_of_type_[t].push_back(static_cast<int>(o));
    fluent_.assign(d.predicates.size(), false);
    deletable_.assign(d.predicates.size(), false);
    for (const auto& a : d.actions) MarkFluents(a.effect);
    for (const auto& g : p.init) {
      const int id = Intern(g.predicate, g.args);
      if (static_cast<int>(in_init_.size()) <= id) in_init_.resize(id + 1, false);
      in_init_[id] = true;
    }
  }

  GroundTask Run() {
    Reachability();
    // Index the reachable fluent atoms in (predicate, args) order.
    std::vector<int> fluent_ids;
    for (int id = 0; id < static_cast<int>(keys_.size()); ++id)
      if (Reached(id) && fluent_[keys_[id][0]]) fluent_ids.push_back(id);
    std::sort(fluent_ids.begin(), fluent_ids.end(), [&](int a, int b) { return keys_[a] < keys_[b]; });
    task_index_.assign(keys_.size(), -1);
    GroundTask task;
    for (int id : fluent_ids) {
      task_index_[id] = static_cast<int>(task.atom_names.size());
      std::vector<int> args(keys_[id].begin() + 1, keys_[id].end());
      task.atom_names.push_back(AtomText(d_, p_, keys_[id][0], args));
      if (InInit(id)) task.init.push_back(task_index_[id]);
    }
    SortUnique(&task.init);
    for (const auto& a : d_.actions) task.action_names.push_back(a.name);
    for (const auto& o : p_.objects) task.object_names.push_back(o.first);
    task.unit_cost = !p_.minimize_total_cost;
    for (std::size_t ai = 0; ai < d_.actions.size(); ++ai) {
      const PddlAction& a = d_.actions[ai];
      for (const auto& args : instances_[ai].reached) BuildOperators(static_cast<int>(ai), a, args, &task);
    }
    std::vector<int> gb(p_.goal_num_slots, -1);
    task.goal = Normalize(p_.goal, &gb, false);
    for (const auto& op : task.operators)
      for (const auto& e : op.effects)
        if (!e.condition.empty()) task.has_conditional_effects = true;
    return task;
  }

 private:
  struct Instances {
    std::vector<std::vector<int>> all;      // every type-correct binding of the parameters
    std::vector<char> done;                 // already found reachable
    std::vector<std::vector<int>> reached;  // in discovery order
  };

  static bool HasWhen(const PddlEffect& e) {
    if (e.kind == EffectKind::kWhen) return true;
    for (const auto& c : e.children)
      if (HasWhen(c)) return true;
    return false;
  }

  void MarkFluents(const PddlEffect& e) {
    if (e.kind == EffectKind::kAdd || e.kind == EffectKind::kDelete) fluent_[e.atom.predicate] = true;
    if (e.kind == EffectKind::kDelete) deletable_[e.atom.predicate] = true;
    for (const auto& c : e.children) MarkFluents(c);
  }

  int Intern(int predicate, const std::vector<int>& args) {
    key_.assign(1, predicate);
    key_.insert(key_.end(), args.begin(), args.end());
    auto it = ids_.find(key_);
    if (it != ids_.end()) return it->second;
    const int id = static_cast<int>(keys_.size());
    ids_.emplace(key_, id);
    keys_.push_back(key_);
    return id;
  }
  int Find(const PddlAtom& a, const std::vector<int>& b) {
    key_.assign(1, a.predicate);
    for (const auto& t : a.args) key_.push_back(t.object >= 0 ? t.object : b[t.var]);
    auto it = ids_.find(key_);
    return it == ids_.end() ? -1 : it->second;
  }
  int FindOrIntern(const PddlAtom& a, const std::vector<int>& b) {
    std::vector<int> args;
    for (const auto& t : a.args) args.push_back(t.object >= 0 ? t.object : b[t.var]);
    return Intern(a.predicate, args);
  }
  bool InInit(int id) const { return id >= 0 && id < static_cast<int>(in_init_.size()) && in_init_[id]; }
  bool Reached(int id) const { return id >= 0 && id < static_cast<int>(reached_.size()) && reached_[id]; }
  void MarkReached(int id) {
    if (static_cast<int>(reached_.size()) <= id) reached_.resize(id + 1, false);
    if (!reached_[id]) {
      reached_[id] = true;
      changed_ = true;
    }
  }

  /// Calls f for every binding of vars over their types.
  void ForEach(const std::vector<PddlVariable>& vars, std::size_t k, std::vector<int>* b, const std::function<void()>& f) {
    if (k == vars.size()) {
      f();
      return;
    }
    for (int o : objects_of_type_[vars[k].type]) {
      (*b)[vars[k].slot] = o;
      ForEach(vars, k + 1, b, f);
    }
  }
  /// Like ForEach but stops as soon as f returns `stop_value`; returns true if it stopped.
  bool Any(const std::vector<PddlVariable>& vars, std::size_t k, std::vector<int>* b, const std::function<bool()>& f) {
    if (k == vars.size()) return f();
    for (int o : objects_of_type_[vars[k].type]) {
      (*b)[vars[k].slot] = o;
      if (Any(vars, k + 1, b, f)) return true;
    }
    return false;
  }

  int Object(const PddlTerm& t, const std::vector<int>& b) const { return t.object >= 0 ? t.object : b[t.var]; }

  /// Relaxed (over-approximate) satisfiability of f (negated if `neg`) in some reachable state.
  bool Possible(const PddlFormula& f, std::vector<int>* b, bool neg) {
    switch (f.kind) {
      case FormulaKind::kTrue: return !neg;
      case FormulaKind::kEquals: return (Object(f.atom.args[0], *b) == Object(f.atom.args[1], *b)) != neg;
      case FormulaKind::kAtom: {
        const int id = Find(f.atom, *b);
        const int pred = f.atom.predicate;
        if (!fluent_[pred]) return InInit(id) != neg;
        if (!neg) return Reached(id);
        return !InInit(id) || deletable_[pred];
      }
      case FormulaKind::kNot: return Possible(f.children[0], b, !neg);
      case FormulaKind::kAnd:
      case FormulaKind::kOr: {
        const bool all = (f.kind == FormulaKind::kAnd) != neg;
        for (const auto& c : f.children) {
          const bool v = Possible(c, b, neg);
          if (all && !v) return false;
          if (!all && v) return true;
        }
        return all;
      }
      case FormulaKind::kImply: {
        if (!neg) return Possible(f.children[0], b, true) || Possible(f.children[1], b, false);
        return Possible(f.children[0], b, false) && Possible(f.children[1], b, true);
      }
      case FormulaKind::kExists:
      case FormulaKind::kForall: {
        const bool all = (f.kind == FormulaKind::kForall) != neg;
        if (all) return !Any(f.vars, 0, b, [&] { return !Possible(f.children[0], b, neg); });
        return Any(f.vars, 0, b, [&] { return Possible(f.children[0], b, neg); });
      }
    }
    return true;
  }

  void CollectAdds(const PddlEffect& e, std::vector<int>* b) {
    switch (e.kind) {
      case EffectKind::kAnd:
        for (const auto& c : e.children) CollectAdds(c, b);
        return;
      case EffectKind::kAdd: MarkReached(FindOrIntern(e.atom, *b)); return;
      case EffectKind::kForall: ForEach(e.vars, 0, b, [&] { CollectAdds(e.children[0], b); }); return;
      case EffectKind::kWhen:
        if (Possible(e.condition, b, false)) CollectAdds(e.children[0], b);
        return;
      default: return;
    }
  }

  void Reachability() {
    for (int id = 0; id < static_cast<int>(keys_.size()); ++id)
      if (InInit(id)) MarkReached(id);
    instances_.resize(d_.actions.size());
    for (const auto& a : d_.actions) has_when_.push_back(HasWhen(a.effect));
    std::size_t total = 0;
    for (std::size_t ai = 0; ai < d_.actions.size(); ++ai) {
      const PddlAction& a = d_.actions[ai];
      std::vector<int> b(a.num_slots, -1);
      ForEach(a.params, 0, &b, [&] {
        instances_[ai].all.emplace_back(b.begin(), b.begin() + a.params.size());
        if (++total > limits_.max_operators)
          throw BadInput(d_.file + ": more than " + std::to_string(limits_.max_operators) + " action instances to ground");
      });
      instances_[ai].done.assign(instances_[ai].all.size(), false);
    }
    // Fixpoint: at most one pass per new atom (plus one), since a pass without new atoms ends it.
    for (std::size_t pass = 0; pass <= keys_.size() + total + 1; ++pass) {
      changed_ = false;
      for (std::size_t ai = 0; ai < d_.actions.size(); ++ai) {
        const PddlAction& a = d_.actions[ai];
        Instances& in = instances_[ai];
        std::vector<int> b(a.num_slots, -1);
        for (std::size_t k = 0; k < in.all.size(); ++k) {
          if (in.done[k]) {
            // Conditional adds may fire once more atoms are reached.
            if (has_when_[ai]) {
              std::copy(in.all[k].begin(), in.all[k].end(), b.begin());
              CollectAdds(a.effect, &b);
            }
            continue;
          }
          std::copy(in.all[k].begin(), in.all[k].end(), b.begin());
          if (!Possible(a.precondition, &b, false)) continue;
          in.done[k] = true;
          in.reached.push_back(in.all[k]);
          changed_ = true;
          CollectAdds(a.effect, &b);
        }
      }
      if (!changed_) return;
    }
    DECLUTTER_DEMAND(false, "grounding reachability did not converge");
  }

  Dnf And(const Dnf& x, const Dnf& y) {
    Dnf out;
    for (const auto& a : x) {
      for (const auto& c : y) {
        GroundCondition t = a;
        t.pos.insert(t.pos.end(), c.pos.begin(), c.pos.end());
        t.neg.insert(t.neg.end(), c.neg.begin(), c.neg.end());
        SortUnique(&t.pos);
        SortUnique(&t.neg);
        if (Contradicts(t)) continue;
        bool dup = false;
        for (const auto& o : out) dup = dup || SameCondition(o, t);
        if (!dup) out.push_back(std::move(t));
        if (out.size() > limits_.max_dnf_terms)
          throw BadInput(d_.file + ": a precondition has more than " + std::to_string(limits_.max_dnf_terms) +
                         " disjuncts after normalisation");
      }
    }
    return out;
  }
  Dnf Or(Dnf x, const Dnf& y) {
    for (const auto& t : y) {
      bool dup = false;
      for (const auto& o : x) dup = dup || SameCondition(o, t);
      if (!dup) x.push_back(t);
    }
    if (x.size() > limits_.max_dnf_terms)
      throw BadInput(d_.file + ": a precondition has more than " + std::to_string(limits_.max_dnf_terms) + " disjuncts");
    return x;
  }

  /// DNF of f (negated if `neg`) over the task's atoms; static and unreachable atoms evaluated away.
  Dnf Normalize(const PddlFormula& f, std::vector<int>* b, bool neg) {
    const Dnf kTrue = {GroundCondition{}};
    const Dnf kFalse = {};
    switch (f.kind) {
      case FormulaKind::kTrue: return neg ? kFalse : kTrue;
      case FormulaKind::kEquals:
        return ((Object(f.atom.args[0], *b) == Object(f.atom.args[1], *b)) != neg) ? kTrue : kFalse;
      case FormulaKind::kAtom: {
        const int id = Find(f.atom, *b);
        if (!fluent_[f.atom.predicate]) return (InInit(id) != neg) ? kTrue : kFalse;
        const int t = id >= 0 ? task_index_[id] : -1;
        if (t < 0) return neg ? kTrue : kFalse;  // never reachable: always false
        GroundCondition c;
        (neg ? c.neg : c.pos).push_back(t);
        return {c};
      }
      case FormulaKind::kNot: return Normalize(f.children[0], b, !neg);
      case FormulaKind::kAnd:
      case FormulaKind::kOr: {
        const bool conj = (f.kind == FormulaKind::kAnd) != neg;
        Dnf acc = conj ? kTrue : kFalse;
        for (const auto& c : f.children) {
          acc = conj ? And(acc, Normalize(c, b, neg)) : Or(acc, Normalize(c, b, neg));
          if (conj && acc.empty()) return acc;
        }
        return acc;
      }
      case FormulaKind::kImply: {
        if (!neg) return Or(Normalize(f.children[0], b, true), Normalize(f.children[1], b, false));
        return And(Normalize(f.children[0], b, false), Normalize(f.children[1], b, true));
      }
      case FormulaKind::kExists:
      case FormulaKind::kForall: {
        const bool conj = (f.kind == FormulaKind::kForall) != neg;
        Dnf acc = conj ? kTrue : kFalse;
        bool dead = false;
        ForEach(f.vars, 0, b, [&] {
          if (dead) return;
          acc = conj ? And(acc, Normalize(f.children[0], b, neg)) : Or(acc, Normalize(f.children[0], b, neg));
          if (conj && acc.empty()) dead = true;
        });
        return acc;
      }
    }
    return kTrue;
  }

  struct RawEffect {
    Dnf condition;
    int atom;  // task index
    bool add;
  };

  void CollectEffects(const PddlEffect& e, std::vector<int>* b, const Dnf& cond, bool conditional, std::vector<RawEffect>* out,
                      int* cost, const std::string& op_text) {
    switch (e.kind) {
      case EffectKind::kAnd:
        for (const auto& c : e.children) CollectEffects(c, b, cond, conditional, out, cost, op_text);
        return;
      case EffectKind::kAdd:
      case EffectKind::kDelete: {
        const int id = Find(e.atom, *b);
        const int t = id >= 0 ? task_index_[id] : -1;
        if (t < 0) {
          // A delete of an atom that is never true does nothing; an add is always of a reached atom.
          DECLUTTER_DEMAND(e.kind == EffectKind::kDelete || cond.empty(), op_text);
          return;
        }
        if (!cond.empty()) out->push_back({cond, t, e.kind == EffectKind::kAdd});
        return;
      }
      case EffectKind::kForall:
        ForEach(e.vars, 0, b, [&] { CollectEffects(e.children[0], b, cond, true, out, cost, op_text); });
        return;
      case EffectKind::kWhen: {
        const Dnf c = And(cond, Normalize(e.condition, b, false));
        if (!c.empty()) CollectEffects(e.children[0], b, c, true, out, cost, op_text);
        return;
      }
      case EffectKind::kIncrease: {
        if (conditional)
          throw BadInput(d_.file + ": " + op_text + ": a cost inside a conditional or universal effect is not supported");
        int value = e.cost.constant;
        if (e.cost.function >= 0) {
          std::vector<int> args;
          for (const auto& t : e.cost.args) args.push_back(Object(t, *b));
          const auto it = p_.function_values.find({e.cost.function, args});
          if (it == p_.function_values.end()) {
            std::string fn = "(" + d_.functions[e.cost.function].name;
            for (int a : args) fn += " " + p_.objects[a].first;
            throw BadInput(p_.file + ": no value for " + fn + ") in :init (needed by " + op_text + ")");
          }
          value = it->second;
        }
        *cost += value;
        return;
      }
    }
  }

  void BuildOperators(int ai, const PddlAction& a, const std::vector<int>& args, GroundTask* task) {
    std::vector<int> b(a.num_slots, -1);
    std::copy(args.begin(), args.end(), b.begin());
    std::string op_text = "(" + a.name;
    for (int o : args) op_text += " " + p_.objects[o].first;
    op_text += ")";
    const Dnf pre = Normalize(a.precondition, &b, false);
    if (pre.empty()) return;
    std::vector<RawEffect> raw;
    int cost = 0;
    // Effects under forall count as conditional for the cost check only if they contain costs.
    CollectEffects(a.effect, &b, Dnf{GroundCondition{}}, false, &raw, &cost, op_text);
    if (task->unit_cost) cost = 1;
    std::set<int> deleted;
    for (const auto& r : raw)
      if (!r.add) deleted.insert(r.atom);
    for (const auto& term : pre) {
      GroundOperator op;
      op.action = ai;
      op.args = args;
      op.pre = term;
      op.cost = cost;
      for (const auto& r : raw) {
        for (GroundCondition c : r.condition) {
          // Simplify against the precondition: drop implied literals; skip contradicted effects.
          bool dead = false;
          for (int p : c.pos) dead = dead || std::binary_search(term.neg.begin(), term.neg.end(), p);
          for (int p : c.neg) dead = dead || std::binary_search(term.pos.begin(), term.pos.end(), p);
          if (dead) continue;
          auto implied_pos = [&](int p) { return std::binary_search(term.pos.begin(), term.pos.end(), p); };
          auto implied_neg = [&](int p) { return std::binary_search(term.neg.begin(), term.neg.end(), p); };
          c.pos.erase(std::remove_if(c.pos.begin(), c.pos.end(), implied_pos), c.pos.end());
          c.neg.erase(std::remove_if(c.neg.begin(), c.neg.end(), implied_neg), c.neg.end());
          if (r.add) {
            // (when (and c (not p)) p) == (when c p), and an add of a true atom does nothing -- unless a
            // delete of p may fire too (the add would then win where, without it, p ends false).
            if (!deleted.count(r.atom)) {
              if (std::binary_search(c.pos.begin(), c.pos.end(), r.atom) || implied_pos(r.atom)) continue;
              c.neg.erase(std::remove(c.neg.begin(), c.neg.end(), r.atom), c.neg.end());
            }
          } else {
            // (when (and c p) (not p)) == (when c (not p)); a delete of a false atom does nothing.
            if (std::binary_search(c.neg.begin(), c.neg.end(), r.atom) || implied_neg(r.atom)) continue;
            c.pos.erase(std::remove(c.pos.begin(), c.pos.end(), r.atom), c.pos.end());
          }
          op.effects.push_back({std::move(c), r.atom, r.add});
        }
      }
      // Unconditional duplicates collapse; effects sorted: unconditional first.
      std::stable_sort(op.effects.begin(), op.effects.end(), [](const GroundEffect& x, const GroundEffect& y) {
        return x.condition.empty() > y.condition.empty();
      });
      task->operators.push_back(std::move(op));
      if (task->operators.size() > limits_.max_operators)
        throw BadInput(d_.file + ": more than " + std::to_string(limits_.max_operators) + " ground operators");
    }
  }

  const PddlDomain& d_;
  const PddlProblem& p_;
  GroundingLimits limits_;
  std::vector<std::vector<int>> objects_of_type_;
  std::vector<bool> fluent_, deletable_;
  std::unordered_map<std::vector<int>, int, KeyHash> ids_;
  std::vector<std::vector<int>> keys_;
  std::vector<int> key_;
  std::vector<bool> in_init_, reached_;
  bool changed_ = false;
  std::vector<Instances> instances_;
  std::vector<bool> has_when_;
  std::vector<int> task_index_;
};

}  // namespace

GroundTask Ground(const PddlDomain& domain, const PddlProblem& problem, const GroundingLimits& limits) {
  Grounder g(domain, problem, limits);
  return g.Run();
}

}  // namespace declutter::pddl
