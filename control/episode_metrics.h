#pragma once
/// @file
/// Episode metrics: plan edit distance, and what an action disturbed (from the ground truth before
/// and after it).

#include <string>
#include <vector>

#include "common/ids.h"
#include "control/ground_truth.h"

namespace declutter::control {

/// Levenshtein distance between two action sequences (insertions, deletions and substitutions of
/// whole actions, each costing 1), e.g. between the first step's plan and the executed actions.
int LevenshteinDistance(const std::vector<std::string>& a, const std::vector<std::string>& b);

/// A non-target object that an action moved.
struct Disturbance {
  ObjectId id;
  double moved_m = 0;      ///< translation of its body
  double turned_rad = 0;   ///< rotation of its body
  bool toppled = false;    ///< it was upright before and is not after (TrueObject::upright)
};

/// The objects (other than `target`) on the table before an action that moved farther than
/// `translation_m`, turned more than `rotation_rad` or toppled. `before` and `after` list the same
/// objects in the same order (GroundTruth::Objects).
std::vector<Disturbance> FindDisturbances(const std::vector<TrueObject>& before, const std::vector<TrueObject>& after,
                                          ObjectId target, double translation_m, double rotation_rad);

}  // namespace declutter::control
