#pragma once
/// @file
/// Episode metrics that need no simulator (issue 8): plan edit distance.

#include <string>
#include <vector>

namespace declutter::control {

/// Levenshtein distance between two action sequences (insertions, deletions and substitutions of
/// whole actions, each costing 1), e.g. between the first step's plan and the executed actions.
int LevenshteinDistance(const std::vector<std::string>& a, const std::vector<std::string>& b);

}  // namespace declutter::control
