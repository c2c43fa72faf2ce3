#include "planning/symbolic_state.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace declutter::planning {
namespace {

std::string Fmt(const char* format, double a = 0, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), format, a, b, c);
  return buf;
}

}  // namespace

std::string ObjectName(ObjectId id) { return "o" + std::to_string(id.value()); }

const Fact* SymbolicState::Find(const GroundAtom& atom) const {
  for (const auto& f : facts)
    if (f.atom == atom) return &f;
  return nullptr;
}

const SymbolicObject* SymbolicState::FindObject(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

namespace {

// The on facts (object i on h), then per object j its block_grasp facts (j not graspable; i blocks
// j's grasp, j resting on i or not) and, where it is graspable, its grasp note.
void AddOnAndGraspFacts(const GripperModel& gripper, const PredicateConfig& config, const std::vector<std::string>& names,
                        FrameGeometry* f, SymbolicState* st) {
  const int n = static_cast<int>(f->objects.size());
  for (int i = 0; i < n; ++i)
    for (int h = 0; h < n; ++h) {
      if (i == h) continue;
      const Verdict v = OnPredicate(*f, i, h, config);
      if (v.holds) st->facts.push_back({{"on", {names[i], names[h]}}, v.reason});
    }
  for (int j = 0; j < n; ++j) {
    const auto& grasp = f->objects[j].grasp;
    if (!grasp.graspable) {
      st->facts.push_back({{"block_grasp", {names[j], names[j]}}, "not graspable: " + grasp.reason});
    } else {
      st->notes.push_back(names[j] + " grasp: " + grasp.reason);
    }
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      const bool support = st->Holds({"on", {names[j], names[i]}});
      const Verdict v = BlockGraspPredicate(f, gripper, i, j, support, config);
      if (v.holds) st->facts.push_back({{"block_grasp", {names[i], names[j]}}, v.reason});
    }
  }
}

}  // namespace

SymbolicState ComputeSymbolicState(const perception::TabletopScene& scene, const GripperModel& gripper,
                                   const PredicateConfig& config) {
  FrameGeometry f = BuildFrameGeometry(scene, gripper, config);
  const int n = static_cast<int>(f.objects.size());
  SymbolicState st;
  std::vector<std::string> names;
  for (const auto& g : f.objects) names.push_back(ObjectName(g.id));
  const auto& dirs = DirectionNames();

  AddOnAndGraspFacts(gripper, config, names, &f, &st);
  // The block_dir facts of object j's pushes (j pushed), and their notes; the pushes' sweeps are
  // kept for the second pass below.
  std::vector<std::array<PushSweeps, 4>> sweeps(n);
  auto add_push_facts = [&](int j) {
    for (int k = 0; k < 4; ++k) {
      const PushGeometry& push = f.objects[j].push[k];
      if (push.off_table)
        st.facts.push_back({{"block_dir", {names[j], names[j], dirs[k]}},
                            "off the table: " + push.length_reason});
      sweeps[j][k] = BuildPushSweeps(&f, gripper, j, k, config);
      for (int i = 0; i < n; ++i) {
        if (i == j) continue;
        const Verdict v = BlockDirPredicate(&f, gripper, sweeps[j][k], i, j, k, config);
        if (v.holds) st.facts.push_back({{"block_dir", {names[i], names[j], dirs[k]}}, v.reason});
      }
      st.notes.push_back(names[j] + " push " + dirs[k] + ": length " + Fmt("%.3f m (", push.length_m) +
                         push.length_reason + "), clearance " +
                         (std::isfinite(push.clearance_m) ? Fmt("%.3f m", push.clearance_m) : std::string("none")) +
                         ", cost " + std::to_string(push.cost));
    }
  };
  for (int j = 0; j < n; ++j) {
    ComputePushes(&f, gripper, j, config);
    add_push_facts(j);
  }
  // An object too wide to be grasped stays on the table: it is pushed only for its neighbours'
  // sake, and the domain takes a push as isolating it (afterwards it blocks nobody). Its pushes go
  // on until the grasps it blocks are clear; where it blocks no grasp but a neighbour's push, that
  // rule stops after one step and the planner would push it again and again by a step, the push
  // it blocks still blocked. So such pushes go on until the pushes it blocks are free (each judged
  // against its hull moved along; the pushed neighbour may find a placement that is free sooner),
  // and their own facts are computed again.
  if (config.geometry.push_length_rule == PushLengthRule::kUntilGraspable) {
    auto index_of = [&](const std::string& name) {
      return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
    };
    auto direction_of = [&](const std::string& dir) {
      return static_cast<int>(std::find(dirs.begin(), dirs.end(), dir) - dirs.begin());
    };
    for (int j = 0; j < n; ++j) {
      if (f.objects[j].grasp.graspable) continue;
      std::vector<std::pair<int, int>> blocked;  // (pushed object, direction) that j blocks
      bool blocks_grasp = false;
      for (const auto& fact : st.facts) {
        if (fact.atom.args.size() < 2 || fact.atom.args[0] != names[j] || fact.atom.args[1] == names[j]) continue;
        if (fact.atom.predicate == "block_grasp") blocks_grasp = true;
        if (fact.atom.predicate == "block_dir")
          blocked.emplace_back(index_of(fact.atom.args[1]), direction_of(fact.atom.args[2]));
      }
      if (blocks_grasp || blocked.empty()) continue;
      auto frees_pushes = [&](int k, double s) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.translation() = s * f.objects[j].push[k].direction_B;
        for (const auto& [i, ki] : blocked)
          if (BlockDirPredicate(&f, gripper, sweeps[i][ki], j, i, ki, config, X).holds) return false;
        return true;
      };
      ComputePushes(&f, gripper, j, config, frees_pushes);
      const std::string pushed_note = names[j] + " push ";
      st.facts.erase(std::remove_if(st.facts.begin(), st.facts.end(),
                                    [&](const Fact& x) {
                                      return x.atom.predicate == "block_dir" && x.atom.args[1] == names[j];
                                    }),
                     st.facts.end());
      st.notes.erase(std::remove_if(st.notes.begin(), st.notes.end(),
                                    [&](const std::string& note) { return note.rfind(pushed_note, 0) == 0; }),
                     st.notes.end());
      add_push_facts(j);
    }
  }
  std::stable_sort(st.facts.begin(), st.facts.end(), [](const Fact& a, const Fact& b) { return a.atom < b.atom; });
  for (int j = 0; j < n; ++j) st.objects.push_back({f.objects[j].id, names[j], f.objects[j]});
  st.stats = f.stats;
  return st;
}

TableClearingProblem ToProblem(const SymbolicState& state, const std::string& name) {
  TableClearingProblem p;
  p.name = name;
  for (const auto& o : state.objects) {
    p.objects.push_back(o.name);
    if (o.geometry.grasp.graspable) p.goal_removed.push_back(o.name);
    for (int k = 0; k < 4; ++k) p.push_cost[{o.name, DirectionNames()[k]}] = o.geometry.push[k].cost;
  }
  for (const auto& f : state.facts) p.init.push_back(f.atom);
  return p;
}

std::string FormatState(const SymbolicState& st) {
  std::ostringstream os;
  os << st.objects.size() << " objects, " << st.facts.size() << " facts\n";
  for (const auto& o : st.objects) {
    const auto& fr = o.geometry.frame;
    os << o.name << ": extents " << Fmt("%.3f x %.3f m, top %.3f m", fr.extents_m.x(), fr.extents_m.y(), fr.top_height_m)
       << ", axes by " << fr.direction_rule << ", "
       << (o.geometry.grasp.graspable ? "graspable" : "NOT graspable") << " (" << o.geometry.grasp.reason << ")\n";
  }
  for (const auto& n : st.notes) os << "  note: " << n << "\n";
  for (const auto& f : st.facts) {
    os << "(" << f.atom.predicate;
    for (const auto& a : f.atom.args) os << " " << a;
    os << ")    ; " << f.reason << "\n";
  }
  return os.str();
}

}  // namespace declutter::planning
