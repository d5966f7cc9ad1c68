// pgbench optimum: the best linear controller of a plant for the protocol's test.
#include "experiment/optimum.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "cli/common.hpp"
#include "cli/usage_error.hpp"
#include "core/error.hpp"
#include "core/file_kind.hpp"
#include "io/context.hpp"
#include "io/output.hpp"
#include "registry/registry.hpp"
#include "runner/thread_pool.hpp"
#include "stats/stats.hpp"

namespace pgbench::cli {
namespace {

struct OptimumOptions {
  ConfigOptions config;
  std::string output = "-";
  int repeats = 1, threads = 0;
  SearchBudget budget;
};

std::vector<double> to_vector(const Vec& v) { return std::vector<double>(v.begin(), v.end()); }

void run_optimum(const OptimumOptions& o, const CLI::App& sub) {
  const Config cfg = build_config(o.config, [&](Config& c) {
    if (sub.count("--repeats")) c.protocol.repeats = o.repeats;
  });
  check_writable(o.output);
  const int threads = o.threads > 0 ? o.threads : hardware_threads();
  const auto plant = make_plant(cfg);
  const auto t0 = std::chrono::steady_clock::now();
  RunContext ctx = make_context(threads);
  Json j;
  j["config"] = echo_json(cfg);
  if (const auto e = exact_optimum(*plant, cfg.protocol.test_steps)) {
    if (!std::isfinite(e->cost) || !std::isfinite(e->dare_cost) || !e->gains.allFinite())
      throw ConfigError("/plant: the exact optimum is not finite (J* = " + format_double(-e->cost) +
                        "): the LQR's matrices overflow double precision; scale the problem down");
    j["exact"] = true;
    j["horizon"] = cfg.protocol.test_steps;
    j["optimum"] = {{"gains", to_vector(e->gains)},
                    {"cost", e->cost},
                    {"gradient_norm", e->gradient_norm},
                    {"iterations", e->iterations},
                    {"converged", e->converged}};
    j["dare"] = {{"gains", to_vector(e->dare_gains)},
                 {"cost", e->dare_cost},
                 {"residual", e->dare_residual},
                 {"iterations", e->dare_iterations},
                 {"trace_p", e->dare_trace_p}};
    spdlog::info("optimum: exact J* = {:.10g} over {} steps (the DARE gain: {:.10g}; DARE residual {:.2g})", -e->cost,
                 cfg.protocol.test_steps, -e->dare_cost, e->dare_residual);
  } else {
    // one search per repeat's test set, in parallel; each is a pure function of (config, repeat)
    const auto n = static_cast<std::size_t>(cfg.protocol.repeats);
    std::vector<SearchResult> found(n);
    parallel_for(n, threads, [&](std::size_t r) { found[r] = search_optimum(cfg, static_cast<int>(r), o.budget); });
    j["exact"] = false;
    j["budget"] = {{"restarts", o.budget.restarts},
                   {"evaluations_per_restart", o.budget.evaluations},
                   {"sigma0", o.budget.sigma0},
                   {"lqr_start", o.budget.lqr_start}};
    Json per = Json::array();
    std::vector<double> costs;
    for (std::size_t r = 0; r < n; ++r) {
      Json runs = Json::array();
      std::vector<double> run_costs;
      for (const auto& run : found[r].runs) {
        runs.push_back({{"from", run.from},
                        {"start", to_vector(run.start)},
                        {"gains", to_vector(run.gains)},
                        {"cost", run.cost},
                        {"evaluations", run.evaluations}});
        run_costs.push_back(run.cost);
      }
      per.push_back({{"repeat", r},
                     {"gains", to_vector(found[r].gains)},
                     {"cost", found[r].cost},
                     {"restart_cost_std", stddev(run_costs)},
                     {"restarts", runs}});
      costs.push_back(found[r].cost);
    }
    j["runs"] = per;
    j["mean_cost"] = mean(costs);
    spdlog::info("optimum: mean best test cost {:.2f} over {} test sets ({} restarts x {} evaluations each)",
                 mean(costs), n, o.budget.restarts, o.budget.evaluations);
  }
  ctx.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json out = envelope(FileKind::kOptimum);
  out["context"] = context_json(ctx);
  for (auto it = j.begin(); it != j.end(); ++it) out[it.key()] = it.value();
  write_output(o.output, dump_json(out));
}

}  // namespace

void setup_optimum(CLI::App& sub) {
  auto o = std::make_shared<OptimumOptions>();
  add_config_options(sub, o->config);
  sub.add_option("--repeats", o->repeats,
                 "test sets searched: those of repeats 0 .. N-1, as train draws them (protocol.repeats, default 20)")
      ->default_str(kPresetDefault);
  in_range(sub.add_option("--restarts", o->budget.restarts,
                          "CMA-ES runs per test set: the first from the linearisation's LQR gain, the others from the "
                          "repeats' initial controllers"),
           1, 1000);
  auto no_lqr = std::make_shared<bool>(false);
  sub.add_flag("--no-lqr-start", *no_lqr, "start every run from a repeat's initial controller");
  in_range(sub.add_option("--evaluations", o->budget.evaluations, "test-set evaluations per run"), 10, 100000000);
  sub.add_option("--sigma0", o->budget.sigma0, "initial step size of each run, gain units")->check(positive_number());
  sub.add_option("--threads", o->threads, "worker threads (0, the default: all cores)");
  sub.add_option("-o,--output", o->output, "JSON output file, - for stdout");
  sub.callback([o, no_lqr, &sub] {
    o->budget.lqr_start = !*no_lqr;
    run_optimum(*o, sub);
  });
}

}  // namespace pgbench::cli
