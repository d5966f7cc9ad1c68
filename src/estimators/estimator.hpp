#pragma once
// The gradient-estimator interface: an estimator designs a batch of episodes at the current
// parameters, and turns the recorded batch into a gradient estimate. Parameters are the four
// gains, plus sigma as a fifth entry when the policy learns its exploration.
#include <cstdint>
#include <span>
#include <vector>

#include "config/config.hpp"
#include "core/rng.hpp"
#include "experiment/rollout.hpp"

namespace pgbench {

// Where the episodes of one estimate come from: start states and random streams indexed by the
// episode's position in the batch, derived from (root seed, repeat, update, episode).
class EpisodeSource {
 public:
  EpisodeSource(const StartConfig& starts, std::uint64_t root, std::uint64_t repeat, std::uint64_t update)
      : starts_(starts), root_(root), repeat_(repeat), update_(update) {}
  State start(std::size_t episode) const;
  std::uint64_t policy_seed(std::size_t episode) const;
  std::uint64_t plant_seed(std::size_t episode) const;
  // Seed of the estimator's own draws (e.g. FD perturbations) for this update.
  std::uint64_t estimator_seed() const;

 private:
  std::uint64_t seed(std::size_t episode, std::uint64_t what) const;
  StartConfig starts_;
  std::uint64_t root_, repeat_, update_;
};

struct GradientEstimate {
  Vec gradient;        // one entry per parameter
  double value = 0.0;  // estimate of J at the parameters (mean return), for irprop+
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  // Training episodes one estimate consumes.
  virtual int episodes() const = 0;
  // Whether the estimator uses the stochastic policy (and can learn sigma).
  virtual bool stochastic() const = 0;
  // Whether estimate() reads the trajectories (states, actions, rewards) or only each episode's
  // length and return; without, learning rolls the batch out without recording it.
  virtual bool needs_trajectories() const { return true; }
  // The episodes of one estimate at `params`.
  virtual std::vector<EpisodeSpec> design(const Vec& params, const EpisodeSource& source) const = 0;
  // The estimate from the batch of design(), recorded (rollout with record = true) when
  // needs_trajectories().
  virtual GradientEstimate estimate(const Vec& params, std::span<const EpisodeSpec> specs,
                                    std::span<const Trajectory> batch) const = 0;
};

// Gains and sigma of a parameter vector (sigma is `fixed_sigma` when params has 4 entries).
inline Vec4 gains_of(const Vec& params) { return params.head<4>(); }
inline double sigma_of(const Vec& params, double fixed_sigma) { return params.size() > 4 ? params[4] : fixed_sigma; }

// sum_t grad log pi(u_t | x_t) of one recorded episode, over gains (and sigma when learned).
Vec episode_score(const Trajectory& tr, const Vec4& gains, double sigma, bool with_sigma);

// The batch of a likelihood-ratio estimator: n episodes of the stochastic policy, each with its
// own start state, exploration stream and plant-noise stream.
std::vector<EpisodeSpec> design_on_policy(const Vec& params, double fixed_sigma, int n, const EpisodeSource& source);

// The factor applied to every gradient for estimator.scale (see docs/methods.md).
double gradient_scale(const std::string& scale, int episodes, int steps, bool is_mean_estimator);

}  // namespace pgbench
