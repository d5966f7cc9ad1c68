#pragma once
// Suggestions for misspelt names: the one place that builds "(did you mean ...)".
#include <cstddef>
#include <string>
#include <vector>

namespace pgbench {

// Levenshtein distance.
std::size_t edit_distance(const std::string& a, const std::string& b);
// The candidate nearest `key` within a third of its length (at least 2 edits), or "".
std::string did_you_mean(const std::string& key, const std::vector<std::string>& candidates);
// " (did you mean \"x\"?)" for the nearest candidate, or "" when none is near.
std::string did_you_mean_suffix(const std::string& key, const std::vector<std::string>& candidates);
// "a, b, c"
std::string join_names(const std::vector<std::string>& names, const std::string& sep = ", ");

}  // namespace pgbench
