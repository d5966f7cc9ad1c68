#include "report/optimality.hpp"

#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "io/optimum_file.hpp"

namespace pgbench::report {

std::vector<Optimum> load_optima(const std::vector<std::string>& files) {
  std::vector<Optimum> out;
  for (const auto& f : files) {
    const OptimumFile file = read_optimum_file(f);
    Optimum o;
    o.file = f;
    o.config = file.config_doc;
    o.exact = file.exact;
    o.costs = file.costs;
    o.budget = file.exact ? std::string("exact")
                          : std::to_string(file.restarts) + " CMA-ES restarts x " + episodes_text(file.evaluations) +
                                " evaluations";
    out.push_back(std::move(o));
  }
  return out;
}

namespace {
// the optimum was searched for the same task: plant, initial controllers (the search starts
// there) and test set (the root seed and the test's size)
bool same_task(const Json& a, const Json& b) {
  for (const char* k : {"plant", "init"})
    if (a.at(k) != b.at(k)) return false;
  for (const char* k : {"seed", "test_episodes", "test_steps"})
    if (a.at("protocol").at(k) != b.at("protocol").at(k)) return false;
  return true;
}
}  // namespace

std::optional<Gaps> repeat_gaps(const Experiment& x, const std::vector<Optimum>& optima) {
  const auto& runs = x.file.runs;
  if (!runs.empty() && runs.front().optimality_gap.has_value()) {
    Gaps g{{}, "exact J(K)"};
    // null in the file is an infinite gap: a diverged run, or a closed loop whose cost overflows
    for (const auto& r : runs) {
      const double v = r.optimality_gap.value_or(NAN);
      g.per_repeat.push_back(std::isfinite(v) ? v : INFINITY);
    }
    return g;
  }
  const Json& cfg = x.file.doc.at("config");
  for (const auto& o : optima) {
    if (!same_task(cfg, o.config) || o.costs.size() < runs.size()) continue;
    Gaps g{{}, std::filesystem::path(o.file).filename().string()};
    for (const auto& r : runs) {
      const auto k = static_cast<std::size_t>(r.run.repeat);
      if (k >= o.costs.size()) return std::nullopt;
      const double opt = o.costs[k];
      const double final_cost = r.run.eval_costs.back();
      g.per_repeat.push_back((opt - final_cost) / std::abs(opt));
    }
    return g;
  }
  return std::nullopt;
}

std::string gap_text(double gap) {
  if (std::isnan(gap)) return "-";
  if (std::isinf(gap)) return gap > 0 ? "inf" : "-inf";
  char b[32];
  if (std::abs(gap) >= 1000.0)
    std::snprintf(b, sizeof b, "%.2g", gap);
  else
    std::snprintf(b, sizeof b, "%.3f", gap);
  return b;
}

}  // namespace pgbench::report
