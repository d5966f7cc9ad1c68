#pragma once
// CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772) as a method: each
// candidate of a generation is one episode of the deterministic policy at the candidate's
// gains, and its return is the candidate's fitness. Its settings, the section /estimator/cmaes,
// and the method; the strategy itself is methods/cma_es.hpp.
#include <memory>
#include <string>

#include "config/core_config.hpp"
#include "methods/method.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

struct CmaEsMethodConfig {
  double sigma0 = 2.0;                 // gain units, the initial step size
  int population = 0;                  // lambda; 0: protocol.episodes_per_update
  bool common_random_numbers = false;  // every candidate of a generation: the same start and noise
};

inline void describe(CmaEsMethodConfig& c, ConfigVisitor& v) {
  v.field("sigma0", c.sigma0, "gain units", "initial step size sigma_0 (the initial covariance is I)",
          Range::positive());
  v.field("population", c.population, "candidates",
          "lambda, the candidates (episodes) of one generation (update); 0: protocol.episodes_per_update (10, at "
          "least the tutorial's 4 + floor(3 ln n) = 8 for the cart-pole's 4 gains, and every evaluation falls "
          "between generations)",
          Range::closed(0, 100000));
  v.flag("common_random_numbers", c.common_random_numbers,
         "all candidates of a generation share the start state and the plant-noise stream");
}

// lambda: population, or protocol.episodes_per_update.
int cma_es_population(const CoreConfig& core, const CmaEsMethodConfig& c);
std::unique_ptr<Method> make_cma_es_method(const CoreConfig& core, const CmaEsMethodConfig& c,
                                           const ParamLayout& layout);
// The bytes CMA-ES holds at once for n gains and population lambda: lambda candidates with their
// steps (3 lambda n doubles) and the covariance, its eigenvectors and the decomposition's
// workspace (about 5 n^2 doubles).
double cma_es_state_bytes(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout);
// Checks: lambda >= 2 (ConfigError naming the field).
void validate_cma_es(const CoreConfig& core, const CmaEsMethodConfig& c);

}  // namespace pgbench
