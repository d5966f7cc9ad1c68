#include "methods/cma_es_method.hpp"

#include <Eigen/Dense>
#include <limits>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "methods/cma_es.hpp"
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

class CmaEsMethod final : public Method {
 public:
  CmaEsMethod(const CmaEsMethodConfig& c, int lambda, const ParamLayout& layout)
      : c_(c), layout_(layout), params_(cma_es_defaults(static_cast<int>(layout.gains()), lambda)) {}
  void reset(const Vec& theta0, std::uint64_t) override {
    es_ = std::make_unique<CmaEs>(layout_.gains_of(theta0), c_.sigma0, params_);
    mean_ = es_->mean();
  }
  int episodes() const override { return params_.lambda; }
  bool needs_trajectories() const override { return false; }
  std::vector<EpisodeSpec> ask(const EpisodeSource& source) override {
    Rng rng(source.estimator_seed());
    const auto candidates = es_->ask(rng);
    std::vector<EpisodeSpec> specs;
    for (std::size_t k = 0; k < candidates.size(); ++k)
      specs.push_back(probe_spec(candidates[k], source, c_.common_random_numbers ? 0 : k));
    return specs;
  }
  bool tell(std::span<const EpisodeSpec>, std::span<const Trajectory> batch) override {
    const bool ok = es_->tell(returns_of(batch));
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
  std::unique_ptr<CmaEs> es_;
  Vec mean_;
};

}  // namespace

int cma_es_population(const CoreConfig& core, const CmaEsMethodConfig& c) {
  return c.population > 0 ? c.population : core.protocol.episodes_per_update;
}

std::unique_ptr<Method> make_cma_es_method(const CoreConfig& core, const CmaEsMethodConfig& c,
                                           const ParamLayout& layout) {
  return std::make_unique<CmaEsMethod>(c, cma_es_population(core, c), layout);
}

double cma_es_state_bytes(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout) {
  const double n = static_cast<double>(layout.gains());
  const double lambda = static_cast<double>(cma_es_population(core, c));
  return 8.0 * (3.0 * lambda * n + 5.0 * n * n);
}

void validate_cma_es(const CoreConfig& core, const CmaEsMethodConfig& c) {
  if (cma_es_population(core, c) < 2)
    throw ConfigError(std::string(c.population > 0 ? "/estimator/cmaes/population" : "/protocol/episodes_per_update") +
                      ": CMA-ES needs at least 2 candidates per generation, got 1");
}

}  // namespace pgbench
