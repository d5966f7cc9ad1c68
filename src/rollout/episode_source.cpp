#include "rollout/episode_source.hpp"

namespace pgbench {

std::uint64_t EpisodeSource::seed(std::size_t episode, std::uint64_t what) const {
  return derive_seed(root_, {repeat_, kStreamTrain, update_, episode, what});
}

State EpisodeSource::start(std::size_t episode) const {
  Rng rng(seed(episode, 0));
  State x(plant_->spec().state_dim());
  plant_->draw_start(rng, x.data());
  return x;
}
std::uint64_t EpisodeSource::policy_seed(std::size_t episode) const { return seed(episode, 1); }
std::uint64_t EpisodeSource::plant_seed(std::size_t episode) const { return seed(episode, 2); }
std::uint64_t EpisodeSource::estimator_seed() const { return derive_seed(root_, {repeat_, kStreamEstimator, update_}); }

std::vector<State> draw_starts(const Plant& plant, int count, Rng& rng) {
  std::vector<State> v;
  v.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    State x(plant.spec().state_dim());
    plant.draw_start(rng, x.data());
    v.push_back(std::move(x));
  }
  return v;
}

}  // namespace pgbench
