#include "experiment/optimum.hpp"

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <string>

#include "core/rng.hpp"
#include "experiment/evaluate.hpp"
#include "experiment/learn.hpp"
#include "experiment/setup.hpp"
#include "methods/cma_es.hpp"
#include "plant/lqr.hpp"
#include "plant/lqr_math.hpp"
#include "registry/registry.hpp"
#include "rollout/rollout.hpp"

namespace pgbench {
namespace {

Vec flat(const Eigen::MatrixXd& k) {  // row-major, as ParamLayout
  Vec v(k.size());
  for (Eigen::Index a = 0; a < k.rows(); ++a)
    for (Eigen::Index j = 0; j < k.cols(); ++j) v[a * k.cols() + j] = k(a, j);
  return v;
}

// The LQR gain (Q = I, R = I) of the plant's linearisation, if the Riccati iteration converges to
// a finite gain that stabilises the linearised loop.
std::optional<Vec> linearisation_lqr_gain(const Plant& plant) {
  const Linearisation lin = linearise(plant);
  const auto n = lin.a.rows(), m = lin.b.cols();
  const DareSolution d = solve_dare(lin.a, lin.b, Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Identity(m, m));
  if (!d.converged || !d.K.allFinite()) return std::nullopt;
  const Vec k = flat(d.K);
  if (closed_loop_spectral_radius(lin, k) >= 1.0) return std::nullopt;
  return k;
}

}  // namespace

SearchResult search_optimum(const Config& cfg, int repeat, const SearchBudget& budget) {
  const auto plant = make_plant(cfg);
  ParamLayout layout = param_layout(cfg, *plant);
  layout.learn_sigma = false;
  const TestSet test = make_test_set(cfg.protocol, *plant, static_cast<std::uint64_t>(repeat));
  const int n = static_cast<int>(layout.gains());
  const CmaEsParams params = cma_es_defaults(n);
  SearchResult out;
  out.cost = -std::numeric_limits<double>::infinity();
  std::vector<EpisodeSpec> specs;
  std::vector<Trajectory> batch;
  const std::optional<Vec> lqr_gain = budget.lqr_start ? linearisation_lqr_gain(*plant) : std::nullopt;
  for (int r = 0; r < budget.restarts; ++r) {
    const auto rr = static_cast<std::uint64_t>(r);
    SearchRun run;
    if (lqr_gain && r == 0) {
      run.start = *lqr_gain;
      run.from = "lqr";
    } else {
      const std::uint64_t k = lqr_gain ? rr - 1 : rr;
      Rng init_rng(derive_seed(cfg.protocol.seed, {k, kStreamInit}));
      run.start = draw_initial_gains(cfg, *plant, layout, init_rng);
      run.from = "init " + std::to_string(k);
    }
    run.gains = run.start;
    run.cost = -std::numeric_limits<double>::infinity();
    Rng rng(derive_seed(cfg.protocol.seed, {static_cast<std::uint64_t>(repeat), rr}));
    auto es = std::make_unique<CmaEs>(run.start, budget.sigma0, params);
    while (run.evaluations + params.lambda <= budget.evaluations) {
      const auto candidates = es->ask(rng);
      specs.clear();
      for (const auto& k : candidates) {
        auto mine = test_specs(k, test.starts, test.noise_seeds);
        specs.insert(specs.end(), mine.begin(), mine.end());
      }
      rollout(*plant, specs, cfg.protocol.test_steps, false, batch);
      std::vector<double> fitness;
      const std::size_t m = test.starts.size();
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        const double cost = summarize_test(std::span<const Trajectory>(batch).subspan(c * m, m)).mean_cost;
        fitness.push_back(cost);
        if (cost > run.cost) {
          run.cost = cost;
          run.gains = candidates[c];
        }
      }
      run.evaluations += params.lambda;
      // a finished run of the strategy (ConditionCov, or a degenerate C) restarts at its mean
      if (!es->tell(fitness) || !es->mean().allFinite()) es = std::make_unique<CmaEs>(run.gains, budget.sigma0, params);
    }
    if (run.cost > out.cost) {
      out.cost = run.cost;
      out.gains = run.gains;
    }
    out.runs.push_back(std::move(run));
  }
  return out;
}

std::optional<ExactOptimum> exact_optimum(const Plant& plant, int steps) {
  const auto* lqr = dynamic_cast<const Lqr*>(&plant);
  if (!lqr) return std::nullopt;
  const LqrProblem p = lqr->problem(steps);
  const DareSolution d = solve_dare(p.A, p.B, p.Q, p.R);
  ExactOptimum o;
  o.dare_gains = flat(d.K);
  o.dare_cost = -lqr_cost(p, d.K);
  o.dare_residual = d.residual;
  o.dare_iterations = d.iterations;
  o.dare_trace_p = d.P.trace();
  const StaticOptimum s = minimise_lqr_cost(p, d.K);
  o.gains = flat(s.K);
  o.cost = -s.cost;
  o.gradient_norm = s.gradient_norm;
  o.iterations = s.iterations;
  o.converged = s.converged;
  return o;
}

}  // namespace pgbench
