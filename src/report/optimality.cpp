#include "report/optimality.hpp"

#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "io/optimum_file.hpp"
#include "registry/registry.hpp"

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

namespace {
// the optimum file that holds the experiment's task: the same plant, initial controllers and test
// set, with an optimum for each of its repeats
const Optimum* optimum_for(const Experiment& x, const std::vector<Optimum>& optima) {
  const Json& cfg = x.file.doc.at("config");
  for (const auto& o : optima)
    if (same_task(cfg, o.config) && o.costs.size() >= x.file.runs.size()) return &o;
  return nullptr;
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
  const Optimum* o = optimum_for(x, optima);
  if (!o) return std::nullopt;
  Gaps g{{}, std::filesystem::path(o->file).filename().string()};
  // runs[k].run.repeat == k (the result file's reader checks it), and o->costs covers them
  for (const auto& r : runs) {
    const double opt = o->costs[static_cast<std::size_t>(r.run.repeat)];
    g.per_repeat.push_back((opt - r.run.eval_costs.back()) / std::abs(opt));
  }
  return g;
}

std::optional<Scores> repeat_scores(const Experiment& x, const std::vector<Optimum>& optima) {
  const auto& runs = x.file.runs;
  if (runs.empty()) return std::nullopt;
  Scores s;
  // one repeat's score, or none when the sampled initial return is already at the optimum's
  const auto add = [&](const ResultRun& r, double ret, double initial, double best, bool exact) {
    if (!(best > initial)) {
      if (exact)
        throw ConfigError(x.file.source + ": repeat " + std::to_string(r.run.repeat) + ": the optimum's return " +
                          std::to_string(best) + " is not above the initial controller's " + std::to_string(initial) +
                          ", so it is no optimum of this task (" + s.source + ")");
      ++s.unscored;
      return;
    }
    if (r.run.diverged || !std::isfinite(ret))
      s.per_repeat.push_back(std::nullopt);
    else
      s.per_repeat.push_back((ret - initial) / (best - initial));
  };
  if (runs.front().optimality_gap.has_value() && x.file.summary.optimum_cost) {
    s.source = "exact J(K)";
    const double best = *x.file.summary.optimum_cost;
    const auto plant = make_plant(x.file.config);
    const int steps = x.file.config.protocol.test_steps;
    for (const auto& r : runs) {
      const Vec k0 = x.file.layout.gains_of(r.run.initial_params);
      const std::optional<double> initial = plant->exact_return(k0.data(), steps);
      if (!initial || !std::isfinite(*initial))
        throw ConfigError(x.file.source + ": repeat " + std::to_string(r.run.repeat) +
                          ": the initial controller has no finite exact cost, so no score is normalised by it");
      add(r, r.final_exact_cost.value_or(NAN), *initial, best, true);
    }
    return s;
  }
  if (x.file.summary.optimum_cost) {
    // an exact optimum, but no exact J(K) of the learned controller (an affine one, u = Kx + u0):
    // its test costs, estimates of the same expected returns, against the exact best
    s.source = "test costs against exact J*";
    for (const auto& r : runs)
      add(r, r.run.eval_costs.back(), r.run.eval_costs.front(), *x.file.summary.optimum_cost, false);
    return s;
  }
  const Optimum* o = optimum_for(x, optima);
  if (!o) return std::nullopt;
  s.source = std::filesystem::path(o->file).filename().string();
  for (const auto& r : runs)
    add(r, r.run.eval_costs.back(), r.run.eval_costs.front(), o->costs[static_cast<std::size_t>(r.run.repeat)], false);
  return s;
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
