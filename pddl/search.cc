#include "pddl/search.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <map>
#include <memory>
#include <queue>

#include "common/error.h"
#include "common/json_reader.h"

namespace declutter::pddl {

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved: return "solved";
    case PlanStatus::kUnsolvable: return "unsolvable";
    case PlanStatus::kTimeout: return "timeout";
    case PlanStatus::kOutOfMemory: return "out of memory";
    case PlanStatus::kInvalidInput: return "invalid input";
    case PlanStatus::kUnsupported: return "unsupported";
    case PlanStatus::kUnavailable: return "unavailable";
    case PlanStatus::kFailed: return "failed";
  }
  return "?";
}

const char* ToString(SearchAlgorithm a) {
  switch (a) {
    case SearchAlgorithm::kAstar: return "astar";
    case SearchAlgorithm::kAstarHmax: return "astar-hmax";
    case SearchAlgorithm::kGbfs: return "gbfs";
    case SearchAlgorithm::kWeightedAstar: return "wastar";
    case SearchAlgorithm::kAnytime: return "anytime";
    case SearchAlgorithm::kUniformCost: return "ucs";
  }
  return "?";
}

namespace {

int Words(const GroundTask& task) { return std::max(1, (task.num_atoms() + 63) / 64); }

bool ConditionHolds(const GroundCondition& c, const StateWord* s) {
  for (int a : c.pos)
    if (!Holds(s, a)) return false;
  for (int a : c.neg)
    if (Holds(s, a)) return false;
  return true;
}

}  // namespace

std::vector<StateWord> InitialState(const GroundTask& task) {
  std::vector<StateWord> s(Words(task), 0);
  for (int a : task.init) s[a >> 6] |= StateWord{1} << (a & 63);
  return s;
}

bool Applicable(const GroundOperator& op, const StateWord* s) { return ConditionHolds(op.pre, s); }

void Apply(const GroundOperator& op, std::vector<StateWord>* s) {
  // Evaluate every condition on the old state, then deletes, then adds.
  thread_local std::vector<char> fire;
  fire.resize(op.effects.size());
  for (std::size_t i = 0; i < op.effects.size(); ++i) fire[i] = ConditionHolds(op.effects[i].condition, s->data());
  for (std::size_t i = 0; i < op.effects.size(); ++i)
    if (fire[i] && !op.effects[i].add) (*s)[op.effects[i].atom >> 6] &= ~(StateWord{1} << (op.effects[i].atom & 63));
  for (std::size_t i = 0; i < op.effects.size(); ++i)
    if (fire[i] && op.effects[i].add) (*s)[op.effects[i].atom >> 6] |= StateWord{1} << (op.effects[i].atom & 63);
}

bool IsGoal(const GroundTask& task, const StateWord* s) {
  for (const auto& g : task.goal)
    if (ConditionHolds(g, s)) return true;
  return false;
}

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

/// Packed states, each stored once, with an open-addressing hash index.
class StateRegistry {
 public:
  explicit StateRegistry(int words) : words_(words), table_(1024, -1) {}

  /// Returns (id, true) for a new state, (id, false) for a known one.
  std::pair<int, bool> Insert(const StateWord* s) {
    if (static_cast<std::size_t>(size() + 1) * 2 > table_.size()) Grow();
    const std::uint64_t h = Hash(s);
    std::size_t mask = table_.size() - 1;
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      const int id = table_[i];
      if (id < 0) {
        const int nid = size();
        pool_.insert(pool_.end(), s, s + words_);
        hashes_.push_back(h);
        table_[i] = nid;
        return {nid, true};
      }
      if (hashes_[id] == h && std::equal(s, s + words_, Get(id))) return {id, false};
    }
  }
  const StateWord* Get(int id) const { return &pool_[static_cast<std::size_t>(id) * words_]; }
  int size() const { return static_cast<int>(hashes_.size()); }
  std::size_t bytes() const {
    return pool_.capacity() * sizeof(StateWord) + hashes_.capacity() * 8 + table_.capacity() * sizeof(int);
  }

 private:
  std::uint64_t Hash(const StateWord* s) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < words_; ++i) {
      h ^= s[i] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdull;
    }
    return h ^ (h >> 33);
  }
  void Grow() {
    std::vector<int> t(table_.size() * 2, -1);
    const std::size_t mask = t.size() - 1;
    for (int id = 0; id < size(); ++id) {
      std::size_t i = hashes_[id] & mask;
      while (t[i] >= 0) i = (i + 1) & mask;
      t[i] = id;
    }
    table_.swap(t);
  }

  int words_;
  std::vector<StateWord> pool_;
  std::vector<std::uint64_t> hashes_;
  std::vector<int> table_;
};

/// Strong stubborn sets (Alkhazraji, Wehrle, Mattmüller, Helmert, "A stubborn set algorithm for
/// optimal planning", ECAI 2012; Wehrle & Helmert, ICAPS 2014): a partial-order reduction that keeps
/// optimality. In state s it starts from the achievers of one unsatisfied goal literal; an applicable
/// operator in the set pulls in every operator it interferes with, an inapplicable one the achievers of
/// one of its unsatisfied precondition literals; only the applicable operators of the set are expanded.
/// Literals: p (achieved by adders of p) and not-p (achieved by deleters of p). Two operators interfere
/// if one makes a precondition literal of the other false or their effects conflict. Used only for
/// tasks without conditional effects and with a single goal conjunction (otherwise: no pruning).
class StubbornSets {
 public:
  explicit StubbornSets(const GroundTask& task) : task_(task) {
    enabled_ = !task.has_conditional_effects && task.goal.size() == 1;
    if (!enabled_) return;
    const int na = task.num_atoms(), no = static_cast<int>(task.operators.size());
    adders_.resize(na);
    deleters_.resize(na);
    pre_pos_of_.resize(na);
    pre_neg_of_.resize(na);
    for (int k = 0; k < no; ++k) {
      const GroundOperator& op = task.operators[k];
      for (const auto& e : op.effects) (e.add ? adders_ : deleters_)[e.atom].push_back(k);
      for (int a : op.pre.pos) pre_pos_of_[a].push_back(k);
      for (int a : op.pre.neg) pre_neg_of_[a].push_back(k);
    }
    interfere_.resize(no);
    std::vector<int> mark(no, -1);
    for (int k = 0; k < no; ++k) {
      const GroundOperator& op = task.operators[k];
      auto add = [&](const std::vector<int>& ops) {
        for (int j : ops)
          if (j != k && mark[j] != k) {
            mark[j] = k;
            interfere_[k].push_back(j);
          }
      };
      for (const auto& e : op.effects) {
        if (e.add) {
          add(pre_neg_of_[e.atom]);  // k disables j
          add(deleters_[e.atom]);    // conflict
        } else {
          add(pre_pos_of_[e.atom]);
          add(adders_[e.atom]);
        }
      }
      for (int a : op.pre.pos) add(deleters_[a]);  // j disables k
      for (int a : op.pre.neg) add(adders_[a]);
    }
    in_set_.assign(no, 0);
  }

  bool enabled() const { return enabled_; }

  /// The operators to expand in packed state s (all applicable ones if disabled), in increasing order.
  void Compute(const StateWord* s, std::vector<int>* out) {
    out->clear();
    const int no = static_cast<int>(task_.operators.size());
    if (!enabled_) {
      for (int k = 0; k < no; ++k)
        if (Applicable(task_.operators[k], s)) out->push_back(k);
      return;
    }
    std::fill(in_set_.begin(), in_set_.end(), 0);
    queue_.clear();
    const GroundCondition& goal = task_.goal[0];
    const std::vector<int>* start = nullptr;
    // The unsatisfied goal literal with the fewest achievers.
    for (int a : goal.pos)
      if (!Holds(s, a) && (!start || adders_[a].size() < start->size())) start = &adders_[a];
    for (int a : goal.neg)
      if (Holds(s, a) && (!start || deleters_[a].size() < start->size())) start = &deleters_[a];
    if (!start) return;  // goal state
    Add(*start);
    for (std::size_t i = 0; i < queue_.size(); ++i) {
      const int k = queue_[i];
      const GroundOperator& op = task_.operators[k];
      if (Applicable(op, s)) {
        Add(interfere_[k]);
        continue;
      }
      const std::vector<int>* best = nullptr;
      for (int a : op.pre.pos)
        if (!Holds(s, a) && (!best || adders_[a].size() < best->size())) best = &adders_[a];
      for (int a : op.pre.neg)
        if (Holds(s, a) && (!best || deleters_[a].size() < best->size())) best = &deleters_[a];
      if (best) Add(*best);
    }
    for (int k : queue_)
      if (Applicable(task_.operators[k], s)) out->push_back(k);
    std::sort(out->begin(), out->end());
  }

 private:
  void Add(const std::vector<int>& ops) {
    for (int j : ops)
      if (!in_set_[j]) {
        in_set_[j] = 1;
        queue_.push_back(j);
      }
  }

  const GroundTask& task_;
  bool enabled_ = false;
  std::vector<std::vector<int>> adders_, deleters_, pre_pos_of_, pre_neg_of_, interfere_;
  std::vector<char> in_set_;
  std::vector<int> queue_;
};

struct BestFirstParams {
  HeuristicKind heuristic = HeuristicKind::kLmCut;
  long long g_weight = 1;   // f = g_weight * g + h_weight * h
  long long h_weight = 1;
  bool goal_at_generation = false;  // GBFS: test successors when generated
  bool reopen = true;               // re-expand states reached again more cheaply
  long long bound = LLONG_MAX;      // prune nodes with g + h >= bound (h admissible)
  // Deferred evaluation: a successor enters the open list with the lower bound max(h(parent) - c, 0)
  // (admissible because h(parent) <= h*(parent) <= c + h*(successor)) and is evaluated when popped; if
  // its real f is larger it goes back with that f. Successors are generated in reverse operator order
  // so that, among equal keys, the first operators of the domain (grasps) are tried first.
  bool lazy = false;
  bool stubborn_sets = false;  // partial-order reduction (optimality-preserving)
  // Stop (as kTimeout) once this many heuristic evaluations are spent: a load-independent budget.
  long long max_evaluations = LLONG_MAX;
};

struct OpenEntry {
  long long f;
  int h;
  std::uint32_t seq;
  int id;
  long long g;
};
struct OpenOrder {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.h != b.h) return a.h > b.h;
    if (a.g != b.g) return a.g > b.g;  // GBFS: the cheaper path among equal h
    return a.seq < b.seq;  // LIFO among equals
  }
};

class BestFirstSearch {
 public:
  BestFirstSearch(const GroundTask& task, const BestFirstParams& params, Heuristic* heuristic, Clock::time_point start,
                  const SearchLimits& limits)
      : task_(task), p_(params), h_(heuristic), start_(start), limits_(limits), reg_(Words(task)), stubborn_(task) {}

  SearchResult Run() {
    SearchResult r;
    const std::size_t memory_limit = limits_.memory_limit_mb * 1024ull * 1024ull;
    std::vector<StateWord> s = InitialState(task_);
    reg_.Insert(s.data());
    Push(0, -1, -1, 0);
    const int h0 = Evaluate(0, &r);
    r.stats.initial_h = h0;
    if (h0 == Heuristic::kInfinity) return Finish(&r, PlanStatus::kUnsolvable, -1);
    if (p_.goal_at_generation && IsGoal(task_, reg_.Get(0))) return Finish(&r, PlanStatus::kSolved, 0);
    if (0 + static_cast<long long>(h0) >= p_.bound && admissible()) return Finish(&r, PlanStatus::kUnsolvable, -1);
    open_.push({p_.h_weight * h0, h0, seq_++, 0, 0});
    std::vector<StateWord> succ;
    while (!open_.empty()) {
      const OpenEntry e = open_.top();
      open_.pop();
      if (e.g != g_[e.id]) continue;  // stale
      if (!p_.reopen && closed_[e.id]) continue;
      if (p_.lazy && !evaluated_[e.id]) {
        const int h = Evaluate(e.id, &r);
        if (h == Heuristic::kInfinity) continue;
        const long long f = p_.g_weight * e.g + p_.h_weight * h;
        if (f > e.f) {
          if (!(admissible() && e.g + h >= p_.bound)) open_.push({f, h, seq_++, e.id, e.g});
          continue;
        }
      }
      closed_[e.id] = 1;
      const StateWord* cur = reg_.Get(e.id);
      if (!p_.goal_at_generation && IsGoal(task_, cur)) return Finish(&r, PlanStatus::kSolved, e.id);
      ++r.stats.expansions;
      if ((r.stats.expansions & 63) == 0) {
        r.stats.peak_memory_bytes = std::max(r.stats.peak_memory_bytes, Bytes());
        if (Seconds(start_) > limits_.time_limit_s) return Finish(&r, PlanStatus::kTimeout, -1);
        if (Bytes() > memory_limit) return Finish(&r, PlanStatus::kOutOfMemory, -1);
      }
      if (r.stats.evaluations >= p_.max_evaluations) return Finish(&r, PlanStatus::kTimeout, -1);
      const int parent_h = h_value_[e.id];
      if (p_.stubborn_sets) {
        stubborn_.Compute(reg_.Get(e.id), &ops_);
      } else {
        ops_.clear();
        for (int k = 0; k < static_cast<int>(task_.operators.size()); ++k)
          if (Applicable(task_.operators[k], reg_.Get(e.id))) ops_.push_back(k);
      }
      const int num_ops = static_cast<int>(ops_.size());
      for (int i = 0; i < num_ops; ++i) {
        const int k = ops_[p_.lazy ? num_ops - 1 - i : i];
        const GroundOperator& op = task_.operators[k];
        succ.assign(reg_.Get(e.id), reg_.Get(e.id) + Words(task_));
        Apply(op, &succ);
        ++r.stats.generated;
        const long long g2 = e.g + op.cost;
        const auto [id, is_new] = reg_.Insert(succ.data());
        if (is_new) {
          Push(g2, e.id, k, Heuristic::kInfinity);
          if (p_.goal_at_generation && IsGoal(task_, reg_.Get(id))) return Finish(&r, PlanStatus::kSolved, id);
          if (p_.lazy) {
            const long long est = admissible() ? std::max<long long>(0, parent_h - op.cost) : parent_h;
            h_value_[id] = static_cast<int>(est);
            if (admissible() && g2 + est >= p_.bound) continue;
            open_.push({p_.g_weight * g2 + p_.h_weight * est, parent_h, seq_++, id, g2});
            continue;
          }
          if (Evaluate(id, &r) == Heuristic::kInfinity) continue;
        } else {
          if (h_value_[id] == Heuristic::kInfinity || g2 >= g_[id]) continue;
          if (!p_.reopen && closed_[id]) {
            g_[id] = g2;  // keep the cheaper parent for the plan, without re-expanding
            parent_[id] = e.id;
            parent_op_[id] = k;
            continue;
          }
          g_[id] = g2;
          parent_[id] = e.id;
          parent_op_[id] = k;
        }
        const int h2 = h_value_[id];
        if (admissible() && g2 + h2 >= p_.bound) continue;
        open_.push({p_.g_weight * g2 + p_.h_weight * h2, h2, seq_++, id, g2});
      }
    }
    return Finish(&r, PlanStatus::kUnsolvable, -1);
  }

 private:
  bool admissible() const { return h_->admissible(); }

  void Push(long long g, int parent, int op, int h) {
    g_.push_back(g);
    parent_.push_back(parent);
    parent_op_.push_back(op);
    h_value_.push_back(h);
    closed_.push_back(0);
    evaluated_.push_back(0);
  }
  int Evaluate(int id, SearchResult* r) {
    ++r->stats.evaluations;
    evaluated_[id] = 1;
    h_value_[id] = h_->Evaluate(reg_.Get(id));
    return h_value_[id];
  }
  std::size_t Bytes() const {
    return reg_.bytes() + g_.capacity() * 8 + (parent_.capacity() + parent_op_.capacity() + h_value_.capacity()) * 4 +
           closed_.capacity() * 2 + open_.size() * sizeof(OpenEntry);
  }
  SearchResult Finish(SearchResult* r, PlanStatus status, int goal_id) {
    r->status = status;
    r->stats.peak_memory_bytes = std::max(r->stats.peak_memory_bytes, Bytes());
    r->stats.search_time_s = Seconds(start_);
    if (goal_id >= 0) {
      for (int id = goal_id, guard = 0; parent_[id] >= 0 && guard <= reg_.size(); id = parent_[id], ++guard)
        r->plan.operators.push_back(OperatorId(parent_op_[id]));
      std::reverse(r->plan.operators.begin(), r->plan.operators.end());
      r->plan.cost = 0;
      for (OperatorId op : r->plan.operators) r->plan.cost += task_.operators[op.value()].cost;
    }
    return std::move(*r);
  }

  const GroundTask& task_;
  BestFirstParams p_;
  Heuristic* h_;
  Clock::time_point start_;
  SearchLimits limits_;
  StateRegistry reg_;
  std::vector<long long> g_;
  std::vector<int> parent_, parent_op_, h_value_;
  std::vector<char> closed_, evaluated_;
  StubbornSets stubborn_;
  std::vector<int> ops_;
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, OpenOrder> open_;
  std::uint32_t seq_ = 0;
};

SearchResult RunBestFirst(const GroundTask& task, const BestFirstParams& params, Clock::time_point start,
                          const SearchLimits& limits) {
  auto h = MakeHeuristic(params.heuristic, task);
  BestFirstSearch search(task, params, h.get(), start, limits);
  return search.Run();
}

/// Dijkstra over explicit state vectors in a std::map: no heuristic, no shared machinery with
/// BestFirstSearch, so that the tests' A*-against-UCS comparison checks two implementations.
SearchResult RunUniformCost(const GroundTask& task, Clock::time_point start, const SearchLimits& limits) {
  SearchResult r;
  struct Node {
    std::vector<StateWord> state;
    int parent;
    int op;
    long long g;
  };
  std::vector<Node> nodes;
  std::map<std::vector<StateWord>, long long> best_g;
  using Item = std::pair<long long, int>;  // (g, node)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  nodes.push_back({InitialState(task), -1, -1, 0});
  best_g[nodes[0].state] = 0;
  open.push({0, 0});
  const std::size_t memory_limit = limits.memory_limit_mb * 1024ull * 1024ull;
  auto finish = [&](PlanStatus status, int goal) {
    r.status = status;
    r.stats.search_time_s = Seconds(start);
    if (goal >= 0) {
      for (int n = goal; nodes[n].parent >= 0; n = nodes[n].parent) r.plan.operators.push_back(OperatorId(nodes[n].op));
      std::reverse(r.plan.operators.begin(), r.plan.operators.end());
      r.plan.cost = nodes[goal].g;
      r.proven_optimal = true;
    }
    return r;
  };
  while (!open.empty()) {
    const auto [g, n] = open.top();
    open.pop();
    if (g > best_g[nodes[n].state]) continue;
    if (IsGoal(task, nodes[n].state.data())) return finish(PlanStatus::kSolved, n);
    ++r.stats.expansions;
    if ((r.stats.expansions & 63) == 0) {
      const std::size_t bytes = nodes.size() * (sizeof(Node) + 2 * nodes[0].state.size() * 8 + 64);
      r.stats.peak_memory_bytes = std::max(r.stats.peak_memory_bytes, bytes);
      if (Seconds(start) > limits.time_limit_s) return finish(PlanStatus::kTimeout, -1);
      if (bytes > memory_limit) return finish(PlanStatus::kOutOfMemory, -1);
    }
    for (int k = 0; k < static_cast<int>(task.operators.size()); ++k) {
      const GroundOperator& op = task.operators[k];
      if (!Applicable(op, nodes[n].state.data())) continue;
      std::vector<StateWord> s = nodes[n].state;
      Apply(op, &s);
      ++r.stats.generated;
      const long long g2 = g + op.cost;
      auto it = best_g.find(s);
      if (it != best_g.end() && it->second <= g2) continue;
      best_g[s] = g2;
      nodes.push_back({std::move(s), n, k, g2});
      open.push({g2, static_cast<int>(nodes.size()) - 1});
    }
  }
  return finish(PlanStatus::kUnsolvable, -1);
}

}  // namespace

Plan EliminateActions(const GroundTask& task, const Plan& plan) {
  Plan best = plan;
  const std::vector<StateWord> init = InitialState(task);
  std::vector<StateWord> s;
  std::vector<char> removed;
  // Each success removes at least one step, so at most |plan| + 1 passes.
  for (std::size_t pass = 0; pass <= plan.operators.size(); ++pass) {
    bool improved = false;
    for (std::size_t i = 0; i < best.operators.size() && !improved; ++i) {
      removed.assign(best.operators.size(), 0);
      removed[i] = 1;
      s = init;
      for (std::size_t j = 0; j < best.operators.size(); ++j) {
        if (removed[j]) continue;
        const GroundOperator& op = task.operators[best.operators[j].value()];
        if (Applicable(op, s.data())) {
          Apply(op, &s);
        } else {
          removed[j] = 1;
        }
      }
      if (!IsGoal(task, s.data())) continue;
      Plan shorter;
      for (std::size_t j = 0; j < best.operators.size(); ++j) {
        if (removed[j]) continue;
        shorter.operators.push_back(best.operators[j]);
        shorter.cost += task.operators[best.operators[j].value()].cost;
      }
      if (shorter.cost > best.cost || (shorter.cost == best.cost && shorter.operators.size() >= best.operators.size()))
        continue;
      best = std::move(shorter);
      improved = true;
    }
    if (!improved) break;
  }
  return best;
}

namespace {
// A satisficing best-first search followed by action elimination (the plan stays valid, only
// redundant actions go); the search time covers both.
SearchResult RunSatisficing(const GroundTask& task, const BestFirstParams& p, Clock::time_point start,
                            const SearchLimits& limits) {
  SearchResult r = RunBestFirst(task, p, start, limits);
  if (r.status == PlanStatus::kSolved) r.plan = EliminateActions(task, r.plan);
  r.stats.search_time_s = Seconds(start);
  return r;
}

// GBFS with h^FF (+ action elimination): the first plan of the satisficing searches.
SearchResult RunGbfsFirstPlan(const GroundTask& task, Clock::time_point start, const SearchLimits& limits) {
  BestFirstParams p;
  p.heuristic = HeuristicKind::kFF;
  p.g_weight = 0;
  p.goal_at_generation = true;
  p.reopen = false;
  p.stubborn_sets = true;
  SearchResult r = RunSatisficing(task, p, start, limits);
  if (r.status == PlanStatus::kSolved) r.improvements.push_back({Seconds(start), r.plan.cost});
  return r;
}

// Restarting weighted A* (Richter, Thayer & Ruml, "The joy of forgetting: faster anytime search via
// restarting", ICAPS 2010; the anytime phase of LAMA, Richter & Westphal, JAIR 2010): rounds of weighted
// A* with LM-cut, w = 3, 2, 1.5, 1, each from scratch and pruned by the cost of the best plan so far
// (g + h >= bound, admissible h), so that a round only returns a strictly cheaper plan. GBFS minimises
// the remaining cost estimate and ignores the cost paid, so its first plan can buy the removal of a
// blocker with an expensive push where a cheap one would do; these rounds repair that. The rounds
// share `max_evaluations` heuristic evaluations (and the time limit); if the last round (w = 1) ends
// within them, the plan is proven optimal. `best` must hold a solved result.
void ImproveByRestartingWeightedAstar(const GroundTask& task, Clock::time_point start, const SearchLimits& limits,
                                      long long max_evaluations, SearchResult* best) {
  const std::pair<long long, long long> weights[] = {{3, 1}, {2, 1}, {3, 2}, {1, 1}};  // (h weight, g weight)
  SearchStatistics total = best->stats;
  long long evaluations_left = max_evaluations;
  for (const auto& [hw, gw] : weights) {
    if (evaluations_left <= 0) break;
    BestFirstParams q;
    q.heuristic = HeuristicKind::kLmCut;
    q.h_weight = hw;
    q.g_weight = gw;
    q.bound = best->plan.cost;
    q.lazy = true;
    q.stubborn_sets = true;
    q.max_evaluations = evaluations_left;
    SearchResult r = RunBestFirst(task, q, start, limits);
    total.expansions += r.stats.expansions;
    total.evaluations += r.stats.evaluations;
    total.generated += r.stats.generated;
    total.peak_memory_bytes = std::max(total.peak_memory_bytes, r.stats.peak_memory_bytes);
    evaluations_left = max_evaluations == LLONG_MAX ? LLONG_MAX : evaluations_left - r.stats.evaluations;
    if (r.status == PlanStatus::kSolved && r.plan.cost < best->plan.cost) {
      best->plan = EliminateActions(task, r.plan);
      best->improvements.push_back({Seconds(start), best->plan.cost});
    }
    // kTimeout: the time limit or the evaluation budget ran out within the round.
    if (r.status == PlanStatus::kTimeout || r.status == PlanStatus::kOutOfMemory) break;
    // The last round (w = 1) proves optimality: it found the optimum below the bound or none.
    if (hw == gw) best->proven_optimal = true;
  }
  total.search_time_s = Seconds(start);
  best->stats = total;
  best->status = PlanStatus::kSolved;
}
}  // namespace

SearchResult Search(const GroundTask& task, SearchAlgorithm algorithm, const SearchLimits& limits) {
  ValidateConfig(limits, "SearchLimits");
  const Clock::time_point start = Clock::now();
  if (task.goal.empty()) {  // the goal simplified to false
    SearchResult r;
    r.status = PlanStatus::kUnsolvable;
    return r;
  }
  switch (algorithm) {
    case SearchAlgorithm::kUniformCost: return RunUniformCost(task, start, limits);
    case SearchAlgorithm::kAstar:
    case SearchAlgorithm::kAstarHmax: {
      BestFirstParams p;
      p.heuristic = algorithm == SearchAlgorithm::kAstar ? HeuristicKind::kLmCut : HeuristicKind::kMax;
      p.lazy = true;
      p.stubborn_sets = true;
      SearchResult r = RunBestFirst(task, p, start, limits);
      r.proven_optimal = r.status == PlanStatus::kSolved;
      return r;
    }
    case SearchAlgorithm::kGbfs: {
      SearchResult best = RunGbfsFirstPlan(task, start, limits);
      if (best.status != PlanStatus::kSolved) return best;
      const double budget = std::ceil(limits.improve_evaluations_x * static_cast<double>(best.stats.evaluations));
      if (budget >= 1)
        ImproveByRestartingWeightedAstar(task, start, limits, budget < 9e18 ? static_cast<long long>(budget) : LLONG_MAX,
                                         &best);
      return best;
    }
    case SearchAlgorithm::kWeightedAstar: {
      BestFirstParams p;
      p.heuristic = HeuristicKind::kFF;
      p.h_weight = 2;
      p.reopen = false;
      p.stubborn_sets = true;
      return RunSatisficing(task, p, start, limits);
    }
    case SearchAlgorithm::kAnytime: {
      SearchResult best = RunGbfsFirstPlan(task, start, limits);
      if (best.status != PlanStatus::kSolved) return best;
      ImproveByRestartingWeightedAstar(task, start, limits, LLONG_MAX, &best);
      return best;
    }
  }
  return {};
}

}  // namespace declutter::pddl
