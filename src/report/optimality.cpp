#include "report/optimality.hpp"

#include <cmath>
#include <filesystem>

#include "config/load.hpp"
#include "core/error.hpp"

namespace pgbench::report {

std::vector<Optimum> load_optima(const std::vector<std::string>& files) {
  std::vector<Optimum> out;
  for (const auto& f : files) {
    const Json j = read_json_file(f);
    if (!j.is_object() || !j.contains("config") || !j.contains("exact"))
      throw InputError(f + ": not a result of pgbench optimum (no config or exact field)");
    Optimum o;
    o.file = f;
    o.config = j.at("config");
    o.exact = j.at("exact").get<bool>();
    if (o.exact) {
      o.costs.assign(static_cast<std::size_t>(o.config.at("protocol").at("repeats").get<int>()),
                     j.at("optimum").at("cost").get<double>());
      o.budget = "exact";
    } else {
      for (const auto& r : j.at("repeats")) o.costs.push_back(r.at("cost").get<double>());
      const Json& b = j.at("budget");
      o.budget = std::to_string(b.at("restarts").get<int>()) + " CMA-ES restarts x " +
                 episodes_text(b.at("evaluations_per_restart").get<int>()) + " evaluations";
    }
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
  const Json& runs = x.result.at("runs");
  if (!runs.empty() && runs.front().contains("optimality_gap")) {
    Gaps g{{}, "exact J(K)"};
    for (const auto& r : runs)
      g.per_repeat.push_back(r.at("optimality_gap").is_number() ? r.at("optimality_gap").get<double>() : NAN);
    return g;
  }
  const Json& cfg = x.result.at("config");
  for (const auto& o : optima) {
    if (!same_task(cfg, o.config) || o.costs.size() < runs.size()) continue;
    Gaps g{{}, std::filesystem::path(o.file).filename().string()};
    for (const auto& r : runs) {
      const auto k = r.at("repeat").get<std::size_t>();
      if (k >= o.costs.size()) return std::nullopt;
      const double opt = o.costs[k];
      const double final_cost = r.at("curve").at("cost").back().get<double>();
      g.per_repeat.push_back((opt - final_cost) / std::abs(opt));
    }
    return g;
  }
  return std::nullopt;
}

std::string gap_text(double gap) {
  if (!std::isfinite(gap)) return "-";
  char b[32];
  if (std::abs(gap) >= 1000.0)
    std::snprintf(b, sizeof b, "%.2g", gap);
  else
    std::snprintf(b, sizeof b, "%.3f", gap);
  return b;
}

}  // namespace pgbench::report
