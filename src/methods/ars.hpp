#pragma once
// Augmented random search (Mania, Guy & Recht, "Simple random search of static linear policies
// is competitive for reinforcement learning", NeurIPS 2018), Algorithm 2 in its four variants:
// V1, V1-t (the top b directions), V2 and V2-t (states normalised by their running mean and
// standard deviation). Its settings, the section /estimator/ars, the step on returns alone, and
// the method.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "config/core_config.hpp"
#include "methods/method.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

struct ArsConfig {
  double step_size = 0.02;             // alpha, gain units (of the normalised state for V2)
  double noise = 0.03;                 // nu, gain units (of the normalised state for V2)
  int top_directions = 0;              // b of the -t variants; 0: ceil(N/2)
  bool common_random_numbers = false;  // both episodes of a direction share start and plant noise
  bool hold_raw_gains = false;         // V2: re-express M when the statistics move (not ARS)
};

inline void describe(ArsConfig& c, ConfigVisitor& v) {
  v.field("step_size", c.step_size, "gain units",
          "alpha: the step is alpha/(b sigma_R) sum_k (r+_k - r-_k) delta_k (gains of the normalised state for V2)",
          Range::positive());
  v.field("noise", c.noise, "gain units", "nu: each direction delta ~ N(0, I) is run at M + nu delta and M - nu delta",
          Range::positive());
  v.field("top_directions", c.top_directions, "directions",
          "b of ars-v1t and ars-v2t: the directions kept, ranked by max(r+, r-); 0: ceil(N/2) of the N = "
          "protocol.episodes_per_update/2 directions (V1 and V2 keep all N)",
          Range::closed(0, 1000000));
  v.flag("common_random_numbers", c.common_random_numbers,
         "the two episodes of a direction share the start state and the plant-noise stream");
  v.flag("hold_raw_gains", c.hold_raw_gains,
         "V2: whenever the state statistics move, re-express M so that the raw-state gains K = M diag(s)^-1 stay as "
         "they were (not ARS, whose M stays fixed in normalised coordinates, so that K moves with the statistics)");
}

// One ARS step from a batch of directions and their returns: the top `top` directions ranked
// by max(r+, r-) (ties: the lower index first), sigma_R the standard deviation (population, as
// numpy's std) of their 2 top returns, and step = alpha/(top sigma_R) sum_k (r+_k - r-_k)
// delta_k, zero when sigma_R is 0.
struct ArsStep {
  Vec step;
  std::vector<std::size_t> used;  // the directions kept, best first
  double sigma_r = 0.0;
};
ArsStep ars_step(std::span<const Vec> deltas, std::span<const double> r_plus, std::span<const double> r_minus,
                 std::size_t top, double alpha);

// Running mean and standard deviation of states (Welford), per component.
class StateStats {
 public:
  explicit StateStats(std::size_t dim = 0) : mean_(Vec::Zero(static_cast<Eigen::Index>(dim))), m2_(mean_) {}
  void add(const double* x);
  std::size_t count() const { return n_; }
  const Vec& mean() const { return mean_; }
  // The sample standard deviation (n - 1); 1 before two states, and 1 for a component whose
  // deviation is below 1e-8 (it is left unscaled).
  Vec scale() const;

 private:
  std::size_t n_ = 0;
  Vec mean_, m2_;
};

// variant: "v1", "v1t", "v2" or "v2t"
std::unique_ptr<Method> make_ars_method(const CoreConfig& core, const ArsConfig& c, const ParamLayout& layout,
                                        const std::string& variant);
// Checks: an even protocol.episodes_per_update and top_directions <= N (ConfigError).
void validate_ars(const CoreConfig& core, const ArsConfig& c);

}  // namespace pgbench
