#include "io/results.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "config/load.hpp"
#include "core/file_kind.hpp"
#include "experiment/optimum.hpp"
#include "io/result_file.hpp"
#include "registry/registry.hpp"
#include "stats/aggregate.hpp"

namespace pgbench {

Json params_json(const Vec& params, const ParamLayout& layout) {
  Json j = Json::object();
  Json g = Json::array();
  for (Eigen::Index i = 0; i < layout.gains_i(); ++i) g.push_back(finite_or_null(params(i)));
  j["gains"] = g;
  if (params.size() > layout.gains_i()) j["sigma"] = finite_or_null(params(layout.gains_i()));
  return j;
}

Json summary_json(const TrainOutput& out) {
  const CurveSummary& s = out.summary;
  Json j;
  j["initial"] = s.initial;
  j["best"] = s.best;
  j["best_episode"] = s.best_episode;
  Json to = Json::object();
  for (const auto& l : s.reached) to[l.name] = l.episode ? Json(*l.episode) : Json(nullptr);
  j["episodes_to"] = to;
  j["final"] = out.curve.empty() ? Json(nullptr) : finite_or_null(out.curve.back().mean);
  j["diverged"] = diverged_count(out);
  return j;
}

Json curve_json(const std::vector<CurvePoint>& curve) {
  Json c = Json::array();
  for (const auto& p : curve) {
    Json e;
    e["episode"] = p.episode;
    e["mean"] = p.mean;
    e["std"] = p.std;
    e["ci95"] = {p.ci95.lo, p.ci95.hi};
    e["n"] = p.n;
    c.push_back(e);
  }
  return c;
}

namespace {

// What a result file's parts share: the layout and, for a plant with a closed form (the LQR),
// every final controller's exact cost and its gap to the exact optimum of the test horizon,
// (J(K) - J*)/|J*| with J = -return >= 0.
struct ResultParts {
  ParamLayout layout;
  std::optional<ExactOptimum> optimum;
  std::vector<std::optional<double>> exact;  // per run: its final controller's exact cost
  std::vector<std::optional<double>> gap;    // per run with a gap: +inf for a diverged run

  ResultParts(const Config& cfg, const TrainOutput& out) {
    const auto plant = make_plant(cfg);
    layout = param_layout(cfg, *plant);
    optimum = exact_optimum(*plant, cfg.protocol.test_steps);
    exact.resize(out.runs.size());
    gap.resize(out.runs.size());
    if (!optimum) return;
    for (std::size_t i = 0; i < out.runs.size(); ++i) {
      const RunResult& r = out.runs[i];
      if (r.final_offset.size() != 0 || r.failed()) continue;
      // a diverged run's gap is the worst there is, +inf (written null), never left out
      double g = std::numeric_limits<double>::infinity();
      if (r.final_params.allFinite()) {
        const Vec gains = layout.gains_of(r.final_params);
        const double e = *plant->exact_return(gains.data(), cfg.protocol.test_steps);
        exact[i] = e;
        if (!r.diverged && std::isfinite(e)) g = (optimum->cost - e) / std::abs(optimum->cost);
      }
      gap[i] = g;
    }
  }
};

Json run_json(const RunResult& r, const ResultParts& parts, std::size_t i) {
  Json e;
  e["repeat"] = r.repeat;
  e["seed"] = r.seed;
  // the same as a decimal string, exact for readers that hold numbers as doubles (jq, JavaScript)
  e["seed_text"] = std::to_string(r.seed);
  e["initial"] = params_json(r.initial_params, parts.layout);
  e["final"] = params_json(r.final_params, parts.layout);
  if (r.final_offset.size() > 0) e["final_offset"] = r.final_offset;
  e["status"] = r.failed() ? "error" : r.diverged ? "diverged" : "ok";
  // an external method's fault: the repeat is no result (readers refuse the file), kept to be read
  if (r.failed()) e["error"] = r.fault.message;
  e["diverged_at_episode"] = r.diverged ? Json(r.diverged_at_episode) : Json(nullptr);
  e["updates"] = r.updates;
  e["episodes_used"] = r.episodes_used;
  e["curve"] = {{"episode", r.eval_episodes}, {"cost", r.eval_costs}};
  if (parts.gap[i]) {
    if (parts.exact[i]) e["final_exact_cost"] = *parts.exact[i];
    e["optimality_gap"] = *parts.gap[i];
  }
  return e;
}

// The result file with "runs" a placeholder (null), in its place.
Json result_head(const Config& cfg, const TrainOutput& out, const RunContext& ctx, const ResultParts& parts) {
  Json j = envelope(FileKind::kResult);
  j["context"] = context_json(ctx);
  j["config"] = echo_json(cfg);
  j["runs"] = nullptr;
  j["curve"] = curve_json(out.curve);
  j["summary"] = summary_json(out);
  if (parts.optimum) {
    std::vector<double> gaps;
    for (const auto& g : parts.gap)
      if (g) gaps.push_back(*g);
    j["summary"]["optimum_cost"] = parts.optimum->cost;
    // over every run, a diverged one as +inf: an aggregate it reaches is infinite (null)
    const auto infinite = std::count_if(gaps.begin(), gaps.end(), [](double g) { return !std::isfinite(g); });
    j["summary"]["optimality_gap"] = {{"mean", gaps.empty() ? Json(nullptr) : Json(mean(gaps))},
                                      {"iqm", gaps.empty() ? Json(nullptr) : Json(interquartile_mean(gaps))},
                                      {"runs", gaps.size()},
                                      {"infinite", infinite}};
  }
  return j;
}

}  // namespace

Json train_result_json(const Config& cfg, const TrainOutput& out, const RunContext& ctx) {
  const ResultParts parts(cfg, out);
  Json j = result_head(cfg, out, ctx, parts);
  Json runs = Json::array();
  for (std::size_t i = 0; i < out.runs.size(); ++i) runs.push_back(run_json(out.runs[i], parts, i));
  j["runs"] = std::move(runs);
  return j;
}

void write_train_result(const Config& cfg, const TrainOutput& out, const RunContext& ctx,
                        const std::function<void(const std::string&)>& sink) {
  const ResultParts parts(cfg, out);
  dump_json_streamed(
      result_head(cfg, out, ctx, parts), "runs", out.runs.size(),
      [&](std::size_t i) { return run_json(out.runs[i], parts, i); }, sink);
}

std::string train_curves_csv(const Config& cfg, const TrainOutput& out, const std::string& name) {
  std::string s = "experiment,method,updater,repeat,seed,episode,cost,status\n";
  const std::string id = name + "," + cfg.estimator.method + "," + updater_column(cfg) + ",";
  for (const auto& r : out.runs)
    for (std::size_t p = 0; p < r.eval_episodes.size(); ++p)
      s += id + std::to_string(r.repeat) + "," + std::to_string(r.seed) + "," + std::to_string(r.eval_episodes[p]) +
           "," + format_double(r.eval_costs[p]) + "," +
           (r.failed()   ? "error"
            : r.diverged ? "diverged"
                         : "ok") +
           "\n";
  return s;
}

}  // namespace pgbench
