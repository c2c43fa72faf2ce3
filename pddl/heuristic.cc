#include "pddl/heuristic.h"

#include <algorithm>
#include <queue>

#include "common/error.h"

namespace declutter::pddl {

const char* ToString(HeuristicKind kind) {
  switch (kind) {
    case HeuristicKind::kBlind: return "blind";
    case HeuristicKind::kMax: return "hmax";
    case HeuristicKind::kAdd: return "hadd";
    case HeuristicKind::kFF: return "ff";
    case HeuristicKind::kLmCut: return "lmcut";
  }
  return "?";
}

namespace {

constexpr int kInf = Heuristic::kInfinity;

/// The delete relaxation of a ground task with not-facts, in flat arrays.
struct RelaxedTask {
  int num_atoms = 0;
  int num_facts = 0;
  int goal_fact = -1;
  std::vector<int> not_fact;  // per atom: its not-fact, or -1
  std::vector<int> cost, ground;  // per relaxed op: cost, ground operator (-1: goal op)
  std::vector<int> pre_begin, pre;  // CSR: pre of op k = pre[pre_begin[k] .. pre_begin[k+1])
  std::vector<int> eff_begin, eff;
  std::vector<int> pre_of_begin, pre_of;  // per fact: ops having it in pre
  std::vector<int> ach_begin, ach;        // per fact: ops having it as effect
  std::vector<int> no_pre_ops;

  int num_ops() const { return static_cast<int>(cost.size()); }
};

void Csr(int n, const std::vector<std::vector<int>>& lists, std::vector<int>* begin, std::vector<int>* flat) {
  begin->assign(n + 1, 0);
  flat->clear();
  for (int i = 0; i < n; ++i) {
    (*begin)[i] = static_cast<int>(flat->size());
    flat->insert(flat->end(), lists[i].begin(), lists[i].end());
  }
  (*begin)[n] = static_cast<int>(flat->size());
}

RelaxedTask BuildRelaxed(const GroundTask& task, bool precise_conditions) {
  RelaxedTask r;
  r.num_atoms = task.num_atoms();
  r.not_fact.assign(r.num_atoms, -1);
  int next = r.num_atoms;
  auto need_not = [&](int atom) {
    if (r.not_fact[atom] < 0) r.not_fact[atom] = next++;
  };
  for (const auto& op : task.operators) {
    for (int a : op.pre.neg) need_not(a);
    for (const auto& e : op.effects)
      for (int a : e.condition.neg) need_not(a);
  }
  for (const auto& g : task.goal)
    for (int a : g.neg) need_not(a);
  r.goal_fact = next++;
  r.num_facts = next;

  std::vector<std::vector<int>> pres, effs;
  auto lits = [&](const GroundCondition& c, std::vector<int>* out) {
    for (int a : c.pos) out->push_back(a);
    for (int a : c.neg) out->push_back(r.not_fact[a]);
  };
  auto eff_fact = [&](const GroundEffect& e) { return e.add ? e.atom : r.not_fact[e.atom]; };
  for (std::size_t k = 0; k < task.operators.size(); ++k) {
    const GroundOperator& op = task.operators[k];
    std::vector<int> pre, eff;
    lits(op.pre, &pre);
    for (const auto& e : op.effects) {
      const int f = eff_fact(e);
      if (f < 0) continue;  // a delete of an atom never needed false
      if (e.condition.empty() || !precise_conditions) {
        eff.push_back(f);
      } else {
        std::vector<int> cpre = pre;
        lits(e.condition, &cpre);
        std::sort(cpre.begin(), cpre.end());
        cpre.erase(std::unique(cpre.begin(), cpre.end()), cpre.end());
        pres.push_back(cpre);
        effs.push_back({f});
        r.cost.push_back(op.cost);
        r.ground.push_back(static_cast<int>(k));
      }
    }
    std::sort(eff.begin(), eff.end());
    eff.erase(std::unique(eff.begin(), eff.end()), eff.end());
    std::sort(pre.begin(), pre.end());
    pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
    if (eff.empty()) continue;
    pres.push_back(pre);
    effs.push_back(eff);
    r.cost.push_back(op.cost);
    r.ground.push_back(static_cast<int>(k));
  }
  for (const auto& g : task.goal) {
    std::vector<int> pre;
    lits(g, &pre);
    pres.push_back(pre);
    effs.push_back({r.goal_fact});
    r.cost.push_back(0);
    r.ground.push_back(-1);
  }
  const int n = r.num_ops();
  Csr(n, pres, &r.pre_begin, &r.pre);
  Csr(n, effs, &r.eff_begin, &r.eff);
  std::vector<std::vector<int>> pre_of(r.num_facts), ach(r.num_facts);
  for (int k = 0; k < n; ++k) {
    if (pres[k].empty()) r.no_pre_ops.push_back(k);
    for (int f : pres[k]) pre_of[f].push_back(k);
    for (int f : effs[k]) ach[f].push_back(k);
  }
  Csr(r.num_facts, pre_of, &r.pre_of_begin, &r.pre_of);
  Csr(r.num_facts, ach, &r.ach_begin, &r.ach);
  return r;
}

/// Generalised Dijkstra over the relaxed task (h^max or h^add) with scratch buffers.
class Explorer {
 public:
  explicit Explorer(const RelaxedTask& r) : r_(r) {
    fact_cost_.resize(r.num_facts);
    unsat_.resize(r.num_ops());
    op_value_.resize(r.num_ops());
    supporter_.resize(r.num_facts);
    trigger_.resize(r.num_ops());
    init_.resize(r.num_facts);
  }

  /// Marks the relaxed initial facts of state s.
  void SetState(const StateWord* s) {
    std::fill(init_.begin(), init_.end(), 0);
    for (int a = 0; a < r_.num_atoms; ++a) {
      if (Holds(s, a)) {
        init_[a] = 1;
      } else if (r_.not_fact[a] >= 0) {
        init_[r_.not_fact[a]] = 1;
      }
    }
  }

  /// Runs the exploration with operator costs `costs`; `additive` selects h^add over h^max. Stops early
  /// once the goal fact is popped when `stop_at_goal`.
  void Run(const std::vector<int>& costs, bool additive, bool stop_at_goal) {
    std::fill(fact_cost_.begin(), fact_cost_.end(), kInf);
    std::fill(supporter_.begin(), supporter_.end(), -1);
    for (int k = 0; k < r_.num_ops(); ++k) {
      unsat_[k] = r_.pre_begin[k + 1] - r_.pre_begin[k];
      op_value_[k] = 0;
      trigger_[k] = -1;
    }
    queue_ = {};
    for (int f = 0; f < r_.num_facts; ++f) {
      if (init_[f]) {
        fact_cost_[f] = 0;
        queue_.push({0, f});
      }
    }
    for (int k : r_.no_pre_ops) Fire(k, costs);
    while (!queue_.empty()) {
      const auto [c, f] = queue_.top();
      queue_.pop();
      if (c > fact_cost_[f]) continue;
      if (stop_at_goal && f == r_.goal_fact) return;
      for (int i = r_.pre_of_begin[f]; i < r_.pre_of_begin[f + 1]; ++i) {
        const int k = r_.pre_of[i];
        if (additive) {
          op_value_[k] = op_value_[k] >= kInf - c ? kInf : op_value_[k] + c;
        } else {
          op_value_[k] = std::max(op_value_[k], c);
        }
        if (--unsat_[k] == 0) {
          trigger_[k] = f;
          Fire(k, costs);
        }
      }
    }
  }

  int fact_cost(int f) const { return fact_cost_[f]; }
  bool reached(int k) const { return unsat_[k] == 0; }
  int trigger(int k) const { return trigger_[k]; }  ///< the last precondition reached (-1: none)
  int supporter(int f) const { return supporter_[f]; }
  bool initial(int f) const { return init_[f] != 0; }

 private:
  void Fire(int k, const std::vector<int>& costs) {
    const int v = op_value_[k] >= kInf - costs[k] ? kInf : op_value_[k] + costs[k];
    for (int i = r_.eff_begin[k]; i < r_.eff_begin[k + 1]; ++i) {
      const int e = r_.eff[i];
      if (v < fact_cost_[e]) {
        fact_cost_[e] = v;
        supporter_[e] = k;
        queue_.push({v, e});
      }
    }
  }

  const RelaxedTask& r_;
  std::vector<int> fact_cost_, unsat_, op_value_, supporter_, trigger_;
  std::vector<char> init_;
  std::priority_queue<std::pair<int, int>, std::vector<std::pair<int, int>>, std::greater<>> queue_;
};

class BlindHeuristic : public Heuristic {
 public:
  explicit BlindHeuristic(const GroundTask& task) : task_(task) {}
  int Evaluate(const StateWord* s) override {
    for (const auto& g : task_.goal) {
      bool ok = true;
      for (int a : g.pos) ok = ok && Holds(s, a);
      for (int a : g.neg) ok = ok && !Holds(s, a);
      if (ok) return 0;
    }
    if (task_.goal.empty()) return kInf;
    int min_cost = kInf;
    for (const auto& op : task_.operators) min_cost = std::min(min_cost, op.cost);
    return task_.operators.empty() ? kInf : min_cost;
  }
  bool admissible() const override { return true; }

 private:
  const GroundTask& task_;
};

class RelaxationHeuristic : public Heuristic {
 public:
  RelaxationHeuristic(const GroundTask& task, HeuristicKind kind)
      : kind_(kind), r_(BuildRelaxed(task, kind != HeuristicKind::kLmCut)), ex_(r_), costs_(r_.cost) {
    if (kind == HeuristicKind::kFF) marked_.assign(task.operators.size(), 0);
    zone_.resize(r_.num_facts);
    seen_.resize(r_.num_facts);
    in_cut_.resize(r_.num_ops());
  }

  bool admissible() const override { return kind_ == HeuristicKind::kMax || kind_ == HeuristicKind::kLmCut; }

  int Evaluate(const StateWord* s) override {
    ex_.SetState(s);
    switch (kind_) {
      case HeuristicKind::kMax:
      case HeuristicKind::kAdd:
        ex_.Run(r_.cost, kind_ == HeuristicKind::kAdd, true);
        return ex_.fact_cost(r_.goal_fact);
      case HeuristicKind::kFF: return EvaluateFF();
      case HeuristicKind::kLmCut: return EvaluateLmCut();
      default: return 0;
    }
  }

 private:
  int EvaluateFF() {
    ex_.Run(r_.cost, true, true);
    if (ex_.fact_cost(r_.goal_fact) == kInf) return kInf;
    // Relaxed plan: the best supporters backwards from the goal.
    std::fill(seen_.begin(), seen_.end(), 0);
    std::fill(marked_.begin(), marked_.end(), 0);
    stack_.assign(1, r_.goal_fact);
    seen_[r_.goal_fact] = 1;
    long long h = 0;
    for (std::size_t guard = 0; !stack_.empty() && guard <= static_cast<std::size_t>(r_.num_facts); ++guard) {
      const int f = stack_.back();
      stack_.pop_back();
      if (ex_.initial(f)) continue;
      const int k = ex_.supporter(f);
      DECLUTTER_DEMAND(k >= 0, f);
      const int g = r_.ground[k];
      if (g >= 0 && !marked_[g]) {
        marked_[g] = 1;
        h += r_.cost[k];
      }
      for (int i = r_.pre_begin[k]; i < r_.pre_begin[k + 1]; ++i) {
        const int p = r_.pre[i];
        if (!seen_[p]) {
          seen_[p] = 1;
          stack_.push_back(p);
        }
      }
    }
    return h >= kInf ? kInf - 1 : static_cast<int>(h);
  }

  int EvaluateLmCut() {
    std::copy(r_.cost.begin(), r_.cost.end(), costs_.begin());
    long long h = 0;
    // First cuts: a goal fact that is false and has a single achiever makes that operator a landmark
    // ({o} is a cut of every relaxed plan). Taking these cuts first is a valid LM-cut cut order and keeps
    // LM-cut from spending a grasp's cost on a disjunctive landmark it shares with pushes.
    if (r_.ach_begin[r_.goal_fact + 1] - r_.ach_begin[r_.goal_fact] == 1) {
      const int goal_op = r_.ach[r_.ach_begin[r_.goal_fact]];
      for (int i = r_.pre_begin[goal_op]; i < r_.pre_begin[goal_op + 1]; ++i) {
        const int f = r_.pre[i];
        if (ex_.initial(f)) continue;
        const int n = r_.ach_begin[f + 1] - r_.ach_begin[f];
        if (n == 0) return kInf;
        if (n != 1) continue;
        const int k = r_.ach[r_.ach_begin[f]];
        h += costs_[k];
        costs_[k] = 0;
      }
    }
    // Every round lowers at least one positive cost to zero, so rounds <= ops + 1.
    for (int round = 0; round <= r_.num_ops() + 1; ++round) {
      ex_.Run(costs_, false, false);
      const int hg = ex_.fact_cost(r_.goal_fact);
      if (hg == kInf) return kInf;
      if (hg == 0) break;
      // Goal zone: facts from which the goal is reached through zero-cost justification edges.
      std::fill(zone_.begin(), zone_.end(), 0);
      zone_[r_.goal_fact] = 1;
      stack_.assign(1, r_.goal_fact);
      while (!stack_.empty()) {
        const int f = stack_.back();
        stack_.pop_back();
        for (int i = r_.ach_begin[f]; i < r_.ach_begin[f + 1]; ++i) {
          const int k = r_.ach[i];
          if (!ex_.reached(k) || costs_[k] != 0) continue;
          const int p = ex_.trigger(k);
          if (p >= 0 && !zone_[p]) {
            zone_[p] = 1;
            stack_.push_back(p);
          }
        }
      }
      // Forward from the initial facts over the justification graph, stopping at the goal zone.
      std::fill(seen_.begin(), seen_.end(), 0);
      cut_.clear();
      stack_.clear();
      for (int f = 0; f < r_.num_facts; ++f) {
        if (ex_.initial(f) && !zone_[f]) {
          seen_[f] = 1;
          stack_.push_back(f);
        }
      }
      auto visit_op = [&](int k) {
        for (int i = r_.eff_begin[k]; i < r_.eff_begin[k + 1]; ++i) {
          const int e = r_.eff[i];
          if (zone_[e]) {
            if (!in_cut_[k]) {
              in_cut_[k] = 1;
              cut_.push_back(k);
            }
          } else if (!seen_[e]) {
            seen_[e] = 1;
            stack_.push_back(e);
          }
        }
      };
      for (int k : r_.no_pre_ops) visit_op(k);
      while (!stack_.empty()) {
        const int f = stack_.back();
        stack_.pop_back();
        for (int i = r_.pre_of_begin[f]; i < r_.pre_of_begin[f + 1]; ++i) {
          const int k = r_.pre_of[i];
          if (ex_.reached(k) && ex_.trigger(k) == f) visit_op(k);
        }
      }
      DECLUTTER_DEMAND(!cut_.empty(), "LM-cut found an empty cut");
      int m = kInf;
      for (int k : cut_) m = std::min(m, costs_[k]);
      DECLUTTER_DEMAND(m > 0, m);
      h += m;
      for (int k : cut_) {
        costs_[k] -= m;
        in_cut_[k] = 0;
      }
    }
    return h >= kInf ? kInf - 1 : static_cast<int>(h);
  }

  HeuristicKind kind_;
  RelaxedTask r_;
  Explorer ex_;
  std::vector<int> costs_;
  std::vector<char> marked_, zone_, seen_, in_cut_;
  std::vector<int> stack_, cut_;
};

}  // namespace

std::unique_ptr<Heuristic> MakeHeuristic(HeuristicKind kind, const GroundTask& task) {
  if (kind == HeuristicKind::kBlind) return std::make_unique<BlindHeuristic>(task);
  return std::make_unique<RelaxationHeuristic>(task, kind);
}

}  // namespace declutter::pddl
