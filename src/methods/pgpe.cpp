// PGPE with symmetric sampling (Sehnke et al. 2010, Section 2.4 and Algorithm 3). With the
// parameters theta ~ N(mu, diag sigma^2) and a deterministic policy, an update draws `pairs`
// perturbations eps_n and runs mu + eps_n and mu - eps_n, with returns r+_n and r-_n. With m the
// best return seen so far (this update's included), rbar_n = (r+_n + r-_n)/2 and b the baseline:
//   mu_i    += alpha_mu    sum_n eps_ni (r+_n - r-_n) / (2m - r+_n - r-_n)
//   sigma_i += alpha_sigma sum_n (rbar_n - b)/(m - b) (eps_ni^2 - sigma_i^2) / sigma_i
// (normalise; the plain rule uses (r+ - r-)/2 and rbar - b). A ratio with a zero denominator
// (r+ = r- = m, or m = b) contributes nothing. Then b <- decay b + (1 - decay) mean_n rbar_n.
#include "methods/pgpe.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/json.hpp"
#include "methods/direct_search.hpp"

namespace pgbench {

void Pgpe::reset(const Vec& mu0) {
  mu_ = mu0;
  sigma_ = Vec::Constant(mu0.size(), c_.sigma0);
  eps_.assign(pairs_, Vec::Zero(mu0.size()));
  baseline_ = 0.0;
  best_ = 0.0;
  started_ = false;
}

const std::vector<Vec>& Pgpe::sample(Rng& rng) {
  for (auto& e : eps_)
    for (Eigen::Index i = 0; i < e.size(); ++i) e[i] = sigma_[i] * rng.normal();
  return eps_;
}

Vec Pgpe::candidate(std::size_t episode) const {
  const Vec& e = eps_[episode / 2];
  return episode % 2 == 0 ? Vec(mu_ + e) : Vec(mu_ - e);
}

bool Pgpe::tell(std::span<const double> returns) {
  double mean_rbar = 0.0;
  for (std::size_t k = 0; k < 2 * pairs_; ++k) {
    best_ = (!started_ && k == 0) ? returns[k] : std::max(best_, returns[k]);
    if (k % 2 == 1) mean_rbar += (returns[k - 1] + returns[k]) / 2.0;
  }
  mean_rbar /= static_cast<double>(pairs_);
  if (!started_) baseline_ = mean_rbar;
  started_ = true;
  Vec dmu = Vec::Zero(mu_.size()), dsigma = Vec::Zero(mu_.size());
  for (std::size_t n = 0; n < pairs_; ++n) {
    const double rp = returns[2 * n], rm = returns[2 * n + 1], rbar = (rp + rm) / 2.0;
    double t = (rp - rm) / 2.0, s = rbar - baseline_;
    if (c_.normalise) {
      const double dt = 2.0 * best_ - rp - rm, ds = best_ - baseline_;
      t = dt > 0.0 ? (rp - rm) / dt : 0.0;
      s = ds > 0.0 ? s / ds : 0.0;
    }
    dmu += t * eps_[n];
    if (c_.sigma_positive_only && !(s > 0.0)) continue;
    for (Eigen::Index i = 0; i < mu_.size(); ++i)
      dsigma[i] += s * (eps_[n][i] * eps_[n][i] - sigma_[i] * sigma_[i]) / sigma_[i];
  }
  mu_ += c_.alpha_mu * dmu;
  sigma_ = (sigma_ + c_.alpha_sigma * dsigma).cwiseMax(c_.sigma_min);
  baseline_ = c_.baseline_decay * baseline_ + (1.0 - c_.baseline_decay) * mean_rbar;
  return mu_.allFinite() && sigma_.allFinite();
}

std::unique_ptr<Method> make_pgpe_method(const CoreConfig& core, const PgpeConfig& c, const ParamLayout& layout) {
  const int episodes = core.protocol.episodes_per_update;
  return std::make_unique<PopulationMethod<Pgpe>>(Pgpe(c, static_cast<std::size_t>(episodes / 2)), episodes,
                                                  c.common_random_numbers ? 2 : 1, layout);
}

void validate_pgpe(const CoreConfig& core, const PgpeConfig& c) {
  if (c.sigma_min > c.sigma0)
    throw ConfigError("/estimator/pgpe/sigma_min: " + format_double(c.sigma_min) + " is above sigma0 (" +
                      format_double(c.sigma0) + "): the floor of every sigma must not exceed its start");
  if (core.protocol.episodes_per_update % 2 != 0)
    throw ConfigError(
        "/protocol/episodes_per_update: PGPE runs symmetric pairs (mu + eps, mu - eps), so it needs an "
        "even number of episodes per update, got " +
        std::to_string(core.protocol.episodes_per_update));
}

}  // namespace pgbench
