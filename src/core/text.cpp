#include "core/text.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

namespace pgbench {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string did_you_mean(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // accept a suggestion within a third of the key's length (at least 2 edits)
  return best_d <= std::max<std::size_t>(2, key.size() / 3) ? best : std::string();
}

std::string did_you_mean_suffix(const std::string& key, const std::vector<std::string>& candidates) {
  // a name in the wrong case: names are lower-case
  std::string lower = key;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower != key)
    for (const auto& c : candidates)
      if (c == lower) return " (names are lower-case: did you mean \"" + c + "\"?)";
  const std::string hint = did_you_mean(key, candidates);
  return hint.empty() ? std::string() : " (did you mean \"" + hint + "\"?)";
}

std::string join_names(const std::vector<std::string>& names, const std::string& sep) {
  std::string s;
  for (const auto& x : names) s += (s.empty() ? "" : sep) + x;
  return s;
}

}  // namespace pgbench
