#include "estimators/estimator.hpp"

#include "experiment/setup.hpp"

namespace pgbench {

std::uint64_t EpisodeSource::seed(std::size_t episode, std::uint64_t what) const {
  return derive_seed(root_, {repeat_, kStreamTrain, update_, episode, what});
}

State EpisodeSource::start(std::size_t episode) const {
  Rng rng(seed(episode, 0));
  return draw_start(starts_, rng);
}
std::uint64_t EpisodeSource::policy_seed(std::size_t episode) const { return seed(episode, 1); }
std::uint64_t EpisodeSource::plant_seed(std::size_t episode) const { return seed(episode, 2); }
std::uint64_t EpisodeSource::estimator_seed() const { return derive_seed(root_, {repeat_, kStreamEstimator, update_}); }

Vec episode_score(const Trajectory& tr, const Vec4& gains, double sigma, bool with_sigma) {
  Vec g = Vec::Zero(with_sigma ? 5 : 4);
  for (std::size_t t = 0; t < static_cast<std::size_t>(tr.length); ++t) {
    g.head<4>() += grad_log_gains(gains, sigma, tr.states[t], tr.actions[t]);
    if (with_sigma) g[4] += grad_log_sigma(gains, sigma, tr.states[t], tr.actions[t]);
  }
  return g;
}

std::vector<EpisodeSpec> design_on_policy(const Vec& params, double fixed_sigma, int n, const EpisodeSource& source) {
  std::vector<EpisodeSpec> specs(static_cast<std::size_t>(n));
  for (std::size_t j = 0; j < specs.size(); ++j) {
    specs[j].gains = gains_of(params);
    specs[j].sigma = sigma_of(params, fixed_sigma);
    specs[j].start = source.start(j);
    specs[j].policy_seed = source.policy_seed(j);
    specs[j].plant_seed = source.plant_seed(j);
  }
  return specs;
}

double gradient_scale(const std::string& scale, int episodes, int steps, bool is_mean_estimator) {
  // Regression estimators (FD, eNAC) do not depend on the number of episodes; VPG's sum over
  // episodes does, and the paper divides it by s (episode_mean).
  double f = 1.0;
  if (is_mean_estimator && scale != "sum") f /= static_cast<double>(episodes);
  if (scale == "step_mean") f /= static_cast<double>(steps);
  return f;
}

}  // namespace pgbench
