#include "methods/cma_es_method.hpp"

#include <Eigen/Dense>
#include <limits>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "methods/cma_es.hpp"
#include "methods/cma_es_uncertainty.hpp"
#include "methods/direct_search.hpp"

namespace pgbench {
namespace {

constexpr double kMaxCondition = 1e14;

// max/min eigenvalue of a symmetric matrix; infinite when it is not positive definite
double condition(const Eigen::MatrixXd& c) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& ev = es.eigenvalues();
  if (es.info() != Eigen::Success || !ev.allFinite() || ev.minCoeff() <= 0.0)
    return std::numeric_limits<double>::infinity();
  return ev.maxCoeff() / ev.minCoeff();
}

// lambda_reev: the candidates evaluated again (0 without uncertainty handling)
int reevaluations(const CmaEsMethodConfig& c, int lambda) {
  return c.uncertainty_handling ? uncertainty_reevaluations(lambda) : 0;
}
// the training episodes of a generation of lambda candidates: (lambda + lambda_reev) x evaluations
int generation_episodes(const CmaEsMethodConfig& c, int lambda) {
  return (lambda + reevaluations(c, lambda)) * c.evaluations;
}

class CmaEsMethod final : public Method {
 public:
  CmaEsMethod(const CmaEsMethodConfig& c, int lambda, const ParamLayout& layout)
      : c_(c),
        layout_(layout),
        params_(cma_es_defaults(static_cast<int>(layout.gains()), lambda)),
        reev_(static_cast<std::size_t>(reevaluations(c, lambda))),
        per_(static_cast<std::size_t>(c.evaluations)) {}
  void reset(const Vec& theta0, std::uint64_t) override {
    es_ = std::make_unique<CmaEs>(layout_.gains_of(theta0), c_.sigma0, params_);
    mean_ = es_->mean();
  }
  int episodes() const override { return generation_episodes(c_, params_.lambda); }
  bool needs_trajectories() const override { return false; }
  // episodes in order: candidate k's evaluations, then candidate i < lambda_reev's re-evaluations;
  // evaluation j of the q-th of these runs on the update's slot q per + j (with common random
  // numbers: j for a first evaluation, per + j for a second, so the two are independent draws)
  std::vector<EpisodeSpec> ask(const EpisodeSource& source) override {
    Rng rng(source.estimator_seed());
    candidates_ = es_->ask(rng);
    std::vector<EpisodeSpec> specs;
    const std::size_t lambda = candidates_.size();
    for (std::size_t q = 0; q < lambda + reev_; ++q) {
      const Vec& x = candidates_[q < lambda ? q : q - lambda];
      const std::size_t base = c_.common_random_numbers ? (q < lambda ? 0 : per_) : q * per_;
      for (std::size_t j = 0; j < per_; ++j) specs.push_back(probe_spec(x, source, base + j));
    }
    return specs;
  }
  bool tell(std::span<const EpisodeSpec>, std::span<const Trajectory> batch) override {
    const std::size_t lambda = candidates_.size();
    std::vector<double> fitness(lambda + reev_);
    for (std::size_t q = 0; q < fitness.size(); ++q) {
      double sum = 0.0;
      for (std::size_t j = 0; j < per_; ++j) sum += batch[q * per_ + j].ret;
      fitness[q] = sum / static_cast<double>(per_);
    }
    bool ok = false;
    if (reev_ == 0) {
      ok = es_->tell(fitness);
    } else {
      const std::span<const double> all(fitness);
      const RankChange m = measure_rank_change(all.first(lambda), all.subspan(lambda));
      ok = es_->tell(m.combined);
      if (m.s > 0.0) es_->scale_sigma(uncertainty_sigma_factor(params_.n));
    }
    if (!es_->mean().allFinite()) return false;
    mean_ = es_->mean();
    // the tutorial's termination criterion ConditionCov (Appendix B.3): the condition number of
    // C above 1e14, or a C that is no longer numerically positive definite, ends the run of the
    // strategy; it restarts from its mean with sigma0 and C = I (no population increase, so the
    // protocol's schedule stays)
    if (!ok || condition(es_->covariance()) > kMaxCondition) es_ = std::make_unique<CmaEs>(mean_, c_.sigma0, params_);
    return true;
  }
  const Vec& current() const override { return mean_; }

 private:
  CmaEsMethodConfig c_;
  ParamLayout layout_;
  CmaEsParams params_;
  std::size_t reev_;  // lambda_reev
  std::size_t per_;   // episodes per evaluation
  std::unique_ptr<CmaEs> es_;
  std::vector<Eigen::VectorXd> candidates_;
  Vec mean_;
};

}  // namespace

int cma_es_population(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout) {
  if (c.population > 0) return c.population;
  const int tutorial = cma_es_defaults(static_cast<int>(layout.gains())).lambda;
  return population_dividing(
      tutorial, core.protocol.eval_every, [&](int lambda) { return generation_episodes(c, lambda); },
      [](int) { return true; });
}

int cma_es_episodes(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout) {
  return generation_episodes(c, cma_es_population(core, c, layout));
}

std::string cma_es_episodes_key(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout) {
  const int lambda = cma_es_population(core, c, layout);
  std::string s = "/estimator/cmaes/population (lambda = " + std::to_string(lambda);
  if (c.population == 0) s += ", the tutorial's default for " + std::to_string(layout.gains()) + " gains";
  if (c.evaluations > 1 || c.uncertainty_handling)
    s += "; " + std::to_string(cma_es_episodes(core, c, layout)) + " episodes per generation: (lambda + " +
         std::to_string(reevaluations(c, lambda)) + " re-evaluated) x " + std::to_string(c.evaluations) +
         " /estimator/cmaes/evaluations";
  return s + ")";
}

std::unique_ptr<Method> make_cma_es_method(const CoreConfig& core, const CmaEsMethodConfig& c,
                                           const ParamLayout& layout) {
  return std::make_unique<CmaEsMethod>(c, cma_es_population(core, c, layout), layout);
}

double cma_es_state_bytes(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout) {
  const double n = static_cast<double>(layout.gains());
  const double lambda = static_cast<double>(cma_es_population(core, c, layout));
  return 8.0 * (3.0 * lambda * n + 5.0 * n * n);
}

void validate_cma_es(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout) {
  if (cma_es_population(core, c, layout) < 2)
    throw ConfigError("/estimator/cmaes/population: CMA-ES needs at least 2 candidates per generation, got 1");
}

void upgrade_cma_es_echo(Json& echo) {
  const Json::json_pointer section("/estimator/cmaes"), per_update("/protocol/episodes_per_update");
  if (!echo.contains(section) || !echo[section].is_object()) return;
  Json& c = echo[section];
  if (c.contains("evaluations") || c.contains("uncertainty_handling")) return;
  c["evaluations"] = 1;
  c["uncertainty_handling"] = false;
  if (c.contains("population") && c["population"] == 0 && echo.contains(per_update)) c["population"] = echo[per_update];
}

}  // namespace pgbench
