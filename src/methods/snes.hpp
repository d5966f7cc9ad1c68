#pragma once
// SNES, separable natural evolution strategies (Wierstra, Schaul, Glasmachers, Sun, Peters &
// Schmidhuber, "Natural Evolution Strategies", JMLR 15, 2014, Algorithm 6, with the defaults of
// its Table 1): a Gaussian search distribution N(mu, diag sigma^2) over the gains, moved along
// the natural gradient of the expected return estimated from rank-based utilities. Its settings,
// the section /estimator/snes, the update rule on returns alone, and the method.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "config/core_config.hpp"
#include "core/rng.hpp"
#include "methods/method.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

struct SnesConfig {
  double sigma0 = 2.0;              // gain units, initial sigma_i of every gain (as CMA-ES's sigma0)
  int population = 0;               // lambda; 0: the paper's 4 + floor(3 ln d), raised to divide eval_every
  double eta_mu = 1.0;              // 1, learning rate of the mean (the paper's 1)
  std::optional<double> eta_sigma;  // 1, learning rate of sigma; null: the paper's (3 + ln d)/(5 sqrt d)
  bool mirrored = false;            // candidates in pairs mu + sigma s, mu - sigma s (lambda even)
};

inline void describe(SnesConfig& c, ConfigVisitor& v) {
  v.field("sigma0", c.sigma0, "gain units", "initial standard deviation sigma_i of every gain's search distribution",
          Range::positive());
  v.field("population", c.population, "candidates",
          "lambda, the candidates (episodes) of one generation (update); 0: the paper's 4 + floor(3 ln d) for d "
          "gains, raised to the smallest number that divides protocol.eval_every (even when mirrored), so that "
          "every test falls between generations: 10 on the cart-pole (8 raised), the Dean et al. LQR and the "
          "double pole (9 raised)",
          Range::closed(0, 100000));
  v.field("eta_mu", c.eta_mu, "1", "learning rate of the mean: mu += eta_mu sigma * sum_k u_k s_k", Range::positive());
  v.field("eta_sigma", c.eta_sigma, "1",
          "learning rate of the standard deviations: sigma *= exp(eta_sigma/2 sum_k u_k (s_k^2 - 1)); null: the "
          "paper's (3 + ln d)/(5 sqrt d)",
          Range::positive());
  v.flag("mirrored", c.mirrored,
         "mirrored sampling: the candidates come in pairs mu + sigma s_k, mu - sigma s_k (lambda must be even)");
}

// The paper's population for d parameters: 4 + floor(3 ln d).
int snes_paper_population(std::size_t d);

// The update rule on returns alone (no plant), for d = mu0.size() parameters and lambda =
// c.population, or the paper's population when it is 0 (rounded up to even when mirrored).
class Snes {
 public:
  Snes(const SnesConfig& c, std::size_t d);
  void reset(const Vec& mu0);
  std::size_t population() const { return lambda_; }
  double eta_sigma() const { return eta_sigma_; }
  // The rank-based utilities u_1 .. u_lambda of ranks 1 (the best) .. lambda: max(0, ln(lambda/2
  // + 1) - ln k) normalised to sum 1, minus 1/lambda (they sum to 0).
  const std::vector<double>& utilities() const { return utilities_; }
  // Draws the generation's standard normal s_k (k < lambda, component by component; mirrored:
  // s_{2j+1} = -s_{2j}) and returns them.
  const std::vector<Vec>& sample(Rng& rng);
  // The candidate z_k = mu + sigma * s_k of sample().
  Vec candidate(std::size_t k) const;
  // The returns of the lambda candidates, in order (higher is better; ties keep sample order):
  // mu += eta_mu sigma * grad_mu, sigma *= exp(eta_sigma/2 grad_sigma), with grad_mu = sum_k u_k
  // s_k and grad_sigma = sum_k u_k (s_k^2 - 1) over the candidates ranked by return. False when
  // mu or sigma became non-finite.
  bool tell(std::span<const double> returns);
  // tell() with given samples (the hand computations of tests/test_snes.cpp).
  bool tell(const std::vector<Vec>& samples, std::span<const double> returns);
  const Vec& mean() const { return mu_; }
  const Vec& sigma() const { return sigma_; }

 private:
  SnesConfig c_;
  std::size_t lambda_;
  double eta_sigma_;
  std::vector<double> utilities_;
  Vec mu_, sigma_;
  std::vector<Vec> s_;
};

// The method's lambda for d gains: population, or the smallest number at least the paper's (and
// even when mirrored) that divides protocol.eval_every (the paper's when none does).
int snes_population(const CoreConfig& core, const SnesConfig& c, std::size_t d);
// The method: one episode of the deterministic policy per candidate, its return the fitness.
std::unique_ptr<Method> make_snes_method(const CoreConfig& core, const SnesConfig& c, const ParamLayout& layout);
// Checks: lambda >= 2, and even when mirrored (ConfigError naming the field).
void validate_snes(const CoreConfig& core, const SnesConfig& c, const ParamLayout& layout);

}  // namespace pgbench
