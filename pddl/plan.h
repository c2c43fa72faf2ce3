#pragma once
/// @file
/// Plans as text in Fast Downward's `sas_plan` format, and an independent plan validator.
///
/// Format: one `(action arg ...)` line per step, then `; cost = N (general cost)` (or `(unit cost)`
/// for a task without :metric). The validator applies a plan on the *lifted* semantics (formulas
/// evaluated under bindings over a set of ground atoms); it shares only the parser with the grounder
/// and the search, so that it checks them.

#include <optional>
#include <string>
#include <vector>

#include "pddl/parser.h"
#include "pddl/planner.h"

namespace declutter::pddl {

/// The sas_plan text of `steps` with total cost `cost`.
std::string WriteSasPlan(const std::vector<PlanStep>& steps, long long cost, bool unit_cost);

/// A plan read from sas_plan text.
struct ParsedPlan {
  std::vector<PlanStep> steps;
  std::optional<long long> cost;  ///< from the `; cost = N` line, if any
};

/// Parses sas_plan text; `file` names it in errors (BadInput "file:line:column: ...").
ParsedPlan ParseSasPlan(const std::string& text, const std::string& file);

/// The verdict of the validator.
struct PlanValidation {
  bool valid = false;
  long long cost = 0;    ///< recomputed cost of the steps that were applied
  int failed_step = -1;  ///< 0-based step that failed, -1 if none (or the goal failed)
  std::string error;     ///< why the plan is invalid (empty if valid)
};

/// Applies `steps` to `problem`'s initial state: every step's action must exist with objects of the
/// right types, its precondition must hold; the goal must hold at the end. Recomputes the cost.
PlanValidation ValidatePlan(const PddlDomain& domain, const PddlProblem& problem, const std::vector<PlanStep>& steps);

}  // namespace declutter::pddl
