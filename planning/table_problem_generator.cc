#include "planning/table_problem_generator.h"

#include <cmath>
#include <set>

#include "common/error.h"
#include "common/json_reader.h"

namespace declutter::planning {

const std::vector<int>& ThesisPushCosts() {
  static const std::vector<int> k = {1, 2, 3, 5, 8, 13, 21, 34, 55, 91, 149};
  return k;
}

TableClearingProblem RandomTableClearingProblem(int n, Rng* rng, const RandomProblemConfig& c) {
  DECLUTTER_THROW_UNLESS(n >= 1 && n <= 200, n);
  ValidateConfig(c, "RandomProblemConfig");
  TableClearingProblem prob;
  prob.name = "random_" + std::to_string(n);
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) {
    prob.objects.push_back("o" + std::to_string(i));
    x[i] = rng->Uniform01();
    y[i] = rng->Uniform01();
  }
  // Expected neighbours ~ n * pi r^2 (ignoring the border).
  const double r = n > 1 ? std::sqrt(c.mean_neighbours / (M_PI * (n - 1))) : 0.0;
  std::vector<std::pair<int, int>> pairs;  // i < j, neighbours
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (std::hypot(x[i] - x[j], y[i] - y[j]) < r) pairs.emplace_back(i, j);
  std::set<GroundAtom> facts;
  std::vector<int> below(n, -1), above(n, -1);
  const auto& dirs = DirectionNames();
  for (const auto& [a, b] : pairs) {
    // Stack: one on the other, keeping chains acyclic (the upper one has the larger index).
    bool stacked = false;
    if (rng->Bernoulli(c.stack_probability) && below[b] < 0 && above[a] < 0) {
      below[b] = a;
      above[a] = b;
      facts.insert({"on", {prob.objects[b], prob.objects[a]}});
      stacked = true;
    }
    // A stacked pair does not block each other's grasp (the upper one is grasped first).
    if (rng->Bernoulli(c.block_grasp_probability) && !stacked) {
      const bool forward = rng->Bernoulli(0.5);
      const int u = forward ? a : b, v = forward ? b : a;
      facts.insert({"block_grasp", {prob.objects[u], prob.objects[v]}});
      if (rng->Bernoulli(c.mutual_probability)) facts.insert({"block_grasp", {prob.objects[v], prob.objects[u]}});
    }
    for (const auto& d : dirs) {
      if (rng->Bernoulli(c.block_dir_probability)) facts.insert({"block_dir", {prob.objects[a], prob.objects[b], d}});
      if (rng->Bernoulli(c.block_dir_probability)) facts.insert({"block_dir", {prob.objects[b], prob.objects[a], d}});
    }
  }
  prob.init.assign(facts.begin(), facts.end());
  const auto& costs = ThesisPushCosts();
  for (const auto& o : prob.objects) {
    for (const auto& d : dirs) {
      int cost = 1;
      if (rng->Bernoulli(c.costly_push_probability)) cost = costs[rng->UniformInt(1, static_cast<std::int64_t>(costs.size()) - 1)];
      prob.push_cost[{o, d}] = cost;
    }
  }
  prob.goal_removed = prob.objects;
  return prob;
}

}  // namespace declutter::planning
