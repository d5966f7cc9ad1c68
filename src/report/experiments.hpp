#pragma once
// A sweep's experiments as the report reads them back from its result files, and the number
// formats of the report's tables.
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/json.hpp"
#include "io/result_file.hpp"

namespace pgbench::report {

struct Curve {
  std::vector<double> episode, mean, lo, hi;
};

struct Experiment {
  std::string name;
  std::string description;  // the sweep's (index.json); empty when it has none
  // what a legend calls it: the description, else the name
  const std::string& label() const { return description.empty() ? name : description; }
  ResultFile file;  // the whole result file, checked (file.doc: its JSON but for "runs" and "curve", read typed)
  Curve curve;
  double initial = 0.0, best = 0.0, final_cost = 0.0;
  int best_episode = 0, diverged = 0, repeats = 0;
  std::optional<int> reach(double level) const {
    for (std::size_t i = 0; i < curve.mean.size(); ++i)
      if (curve.mean[i] >= level) return static_cast<int>(curve.episode[i]);
    return std::nullopt;
  }
};

inline std::string f1(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", x);
  return b;
}
inline std::string f2(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", x);
  return b;
}
inline std::string f3(double x) {
  char b[32];
  std::snprintf(b, sizeof b, std::abs(x) < 1e4 ? "%.3f" : "%.3g", x);
  return b;
}
// a test cost: one decimal; three below 10; 3 significant digits once it is too large for one
// decimal to be read (a controller whose gains have run off on an unbounded plant)
inline std::string cost_text(double x) {
  char b[32];
  if (std::abs(x) < 10.0)  // a small cost (the double integrator's J* = 2.95): three decimals
    std::snprintf(b, sizeof b, "%.3f", x);
  else if (std::abs(x) < 1e6)
    return f1(x);
  else
    std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}
inline std::string significant(double x, int digits) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

inline std::string episodes_text(const std::optional<int>& e) {
  if (!e) return "-";
  std::string s = std::to_string(*e);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<std::size_t>(i), ",");
  return s;
}
inline std::string paper_episodes(const Json& v) { return v.is_null() ? "-" : episodes_text(v.get<int>()); }

// The levels of a table of experiments: `given` (absolute test returns, --level) when not
// empty; else the levels their plants declare (or protocol.levels) when all declare the same;
// else none.
std::vector<Level> table_levels(const std::vector<double>& given, const std::vector<const Experiment*>& xs);

// The experiments of a sweep by name.
using Experiments = std::map<std::string, Experiment>;

// Reads a sweep's output folder through the checked readers (io/sweep_index.hpp): `index` gets
// its index.json, and every experiment listed there is read from its result file. Throws
// InputError / ConfigError naming the file and the JSON pointer.
Experiments load_experiments(const std::string& dir, Json& index);
// The same for one train result: one experiment, named after the file's stem, and `index` what a
// sweep of it alone would have (the result's context, the experiment's name, method and updater).
Experiments load_train_result(const std::string& file, Json& index);

}  // namespace pgbench::report
