#pragma once
/// @file
/// The decision's part of a step in the episode record (episode.json "steps"), one function per
/// field, each from plain planning data so that it can be tested alone: the facts with their
/// reasons, each object's geometry, and why nothing could be planned.

#include <nlohmann/json.hpp>

#include <string>

#include "planning/backtracking.h"
#include "planning/symbolic_state.h"

namespace declutter::control {

/// A fact as PDDL text, e.g. "(block_grasp o2 o1)".
std::string FactText(const planning::Fact& fact);

/// The step's "facts": per fact of `state`, in its order, {"fact": PDDL text, "reason": the check that fired}.
nlohmann::json FactsJson(const planning::SymbolicState& state);

/// The step's "geometry": per object of `state`, its extents [m], top [m], grasp (graspable, reason,
/// position in B [m], closing yaw about B's z [rad]) and pushes (length [m], cost, off_table).
nlohmann::json GeometryJson(const planning::SymbolicState& state);

/// The "objects" of a step's "no_plan": per object of `state`, why it is not cleared: "grasp" when it
/// is not graspable, "unreachable" when backtracking dropped it (every action infeasible), and
/// "blocked_by" the facts (PDDL text) naming it as the blocked object (second argument) and another
/// object as the blocker (first argument).
nlohmann::json NoPlanReasons(const planning::SymbolicState& state, const planning::BacktrackingResult& plan);

}  // namespace declutter::control
