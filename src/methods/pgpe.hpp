#pragma once
// PGPE, policy gradients with parameter-based exploration (Sehnke, Osendorfer, Rueckstiess,
// Graves, Peters & Schmidhuber, Neural Networks 23(4), 2010), with symmetric sampling: its
// settings, the section /estimator/pgpe, the update rule on returns alone, and the method.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "config/core_config.hpp"
#include "core/rng.hpp"
#include "methods/method.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

struct PgpeConfig {
  double alpha_mu = 0.2;               // 1 (normalised) or gain units per return unit (plain)
  double alpha_sigma = 0.1;            // same units as alpha_mu
  double sigma0 = 2.0;                 // gain units, initial exploration of every gain
  double sigma_min = 1e-3;             // gain units, floor of every sigma_i
  bool normalise = true;               // the paper's reward normalisation for symmetric sampling
  double baseline_decay = 0.9;         // b <- decay b + (1 - decay) mean return of the update
  bool sigma_positive_only = true;     // adapt sigma only from pairs better than the baseline
  bool common_random_numbers = false;  // both episodes of a pair share start and plant noise
};

inline void describe(PgpeConfig& c, ConfigVisitor& v) {
  v.field("alpha_mu", c.alpha_mu, "1",
          "step size of the mean; with normalise the step of gain i is alpha_mu eps_i (r+ - r-)/(2m - r+ - r-), "
          "without it alpha_mu eps_i (r+ - r-)/2 (then in gain units per return unit)",
          Range::positive());
  v.field("alpha_sigma", c.alpha_sigma, "1",
          "step size of the exploration: alpha_sigma (rbar - b)/(m - b) (eps_i^2 - sigma_i^2)/sigma_i with "
          "normalise, alpha_sigma (rbar - b) (eps_i^2 - sigma_i^2)/sigma_i without",
          Range::non_negative());
  v.field("sigma0", c.sigma0, "gain units", "initial standard deviation of every gain's perturbation",
          Range::positive());
  v.field("sigma_min", c.sigma_min, "gain units", "lower bound of every sigma_i", Range::positive());
  v.flag("normalise", c.normalise,
         "the paper's reward normalisation for symmetric sampling, by the best return m seen so far; false: the "
         "plain symmetric-sampling gradient");
  v.field("baseline_decay", c.baseline_decay, "1",
          "the moving-average baseline: b <- decay b + (1 - decay) rbar after every update (b starts at the first "
          "update's mean return)",
          Range::closed(0.0, 1.0));
  v.flag("sigma_positive_only", c.sigma_positive_only,
         "adapt sigma only from the pairs whose mean return rbar beats the baseline (as the authors' PyBrain code)");
  v.flag("common_random_numbers", c.common_random_numbers,
         "the two episodes of a pair share the start state and the plant-noise stream");
}

// The update rule on returns alone (no plant): `pairs` symmetric samples per update.
class Pgpe {
 public:
  Pgpe(const PgpeConfig& c, std::size_t pairs) : c_(c), pairs_(pairs) {}
  void reset(const Vec& mu0);
  // Draws the perturbations eps_n ~ N(0, diag sigma^2), n < pairs, component by component.
  const std::vector<Vec>& sample(Rng& rng);
  // The candidates of sample(): mu + eps_n is episode 2n, mu - eps_n episode 2n + 1.
  Vec candidate(std::size_t episode) const;
  // Returns of the 2 pairs episodes, in candidate order; moves mu, sigma, the baseline and m.
  // False when mu or sigma became non-finite.
  bool tell(std::span<const double> returns);
  const Vec& mean() const { return mu_; }
  const Vec& sigma() const { return sigma_; }
  double baseline() const { return baseline_; }
  double best() const { return best_; }

 private:
  PgpeConfig c_;
  std::size_t pairs_;
  Vec mu_, sigma_;
  std::vector<Vec> eps_;
  double baseline_ = 0.0, best_ = 0.0;
  bool started_ = false;
};

// The method: 2 pairs = protocol.episodes_per_update episodes of the deterministic policy.
std::unique_ptr<Method> make_pgpe_method(const CoreConfig& core, const PgpeConfig& c, const ParamLayout& layout);
// Checks: an even protocol.episodes_per_update (ConfigError naming the field).
// episodes per update even (symmetric pairs); sigma_min at most sigma0 (a floor above the start
// would raise every sigma at the first update)
void validate_pgpe(const CoreConfig& core, const PgpeConfig& c);

}  // namespace pgbench
