#pragma once
/// @file
/// A seeded random generator of table-clearing problems (for tests and `declutter bench planner`).
///
/// Objects are dropped at random positions on a unit square; neighbours (closer than a radius chosen
/// for `mean_neighbours`) are where the relations live: stacks (`on`, at most one object on another,
/// no cycles), grasp blockers (`block_grasp`), mutual grasp blockers (both ways, which forces a push
/// unless one of them can be cleared otherwise) and push blockers (`block_dir`). Push costs take the
/// values of the thesis' cost function ceil(exp(100 (0.05 - d))) for clearances d in {0.05, 0.045, ...,
/// 0}: 1, 2, 3, 5, 8, 13, 21, 34, 55, 91, 149, mostly 1.

#include <cstdint>

#include "common/config_fields.h"
#include "common/rng.h"
#include "planning/table_problem.h"

namespace declutter {
class JsonReader;
}

namespace declutter::planning {

/// Parameters of the random problem generator (house rule 7).
#define DECLUTTER_RANDOM_PROBLEM_CONFIG_FIELDS(FIELD)                                                                  \
  FIELD(double, mean_neighbours, 2.0, InRange(0, 1000), "expected neighbours per object")                              \
  FIELD(double, stack_probability, 0.15, InRange(0, 1), "an object is put on a free neighbour")                        \
  FIELD(double, block_grasp_probability, 0.35, InRange(0, 1), "a neighbour blocks the object's grasp")                 \
  FIELD(double, mutual_probability, 0.3, InRange(0, 1), "a grasp-blocking pair blocks both ways")                      \
  FIELD(double, block_dir_probability, 0.25, InRange(0, 1), "a neighbour blocks a push direction (per direction)")     \
  FIELD(double, costly_push_probability, 0.4, InRange(0, 1), "a push has a cost above 1")
struct RandomProblemConfig {
  DECLUTTER_CONFIG_FIELDS(DECLUTTER_RANDOM_PROBLEM_CONFIG_FIELDS)
};

/// The thesis' push-cost values (docs/facts/thesis-implementation.md §1.2, getCost), ascending.
const std::vector<int>& ThesisPushCosts();

/// A random problem with `num_objects` objects (1..200) named o0..o{n-1}; every object in the goal.
/// The same seed and config give the same problem. Throws BadInput for a bad count or config.
TableClearingProblem RandomTableClearingProblem(int num_objects, Rng* rng, const RandomProblemConfig& config = {});

}  // namespace declutter::planning
