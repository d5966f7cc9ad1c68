#pragma once
// CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772) as a method: each
// candidate of a generation runs `evaluations` episodes of the deterministic policy at the
// candidate's gains, and their mean return is the candidate's fitness. With uncertainty handling
// it is UH-CMA-ES (Hansen, Niederberger, Guzzella & Koumoutsakos, IEEE TEC 13(1), 2009): the
// first lambda_reev candidates are evaluated again, the candidates are ranked by the sum of
// their two ranks, and sigma grows when the second evaluations move the ranking more than a
// random re-draw would (methods/cma_es_uncertainty.hpp). Its settings, the section
// /estimator/cmaes, and the method; the strategy itself is methods/cma_es.hpp.
#include <memory>
#include <string>

#include "config/core_config.hpp"
#include "core/json.hpp"
#include "methods/method.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

struct CmaEsMethodConfig {
  double sigma0 = 2.0;  // gain units, the initial step size
  // lambda; 0: the tutorial's 4 + floor(3 ln n) for n gains, raised so that a generation's
  // episodes divide protocol.eval_every
  int population = 0;
  int evaluations = 1;                 // episodes per candidate (and per re-evaluation); fitness: their mean
  bool common_random_numbers = false;  // every candidate of a generation: the same starts and noise
  bool uncertainty_handling = false;   // UH-CMA-ES: re-evaluate, measure the rank change, raise sigma
};

inline void describe(CmaEsMethodConfig& c, ConfigVisitor& v) {
  v.field("sigma0", c.sigma0, "gain units", "initial step size sigma_0 (the initial covariance is I)",
          Range::positive());
  v.field("population", c.population, "candidates",
          "lambda, the candidates of one generation (update); 0: the tutorial's 4 + floor(3 ln n) for n gains, "
          "raised to the smallest lambda whose generation of episodes divides protocol.eval_every (10 on the "
          "cart-pole's 4 gains with eval_every 50)",
          Range::closed(0, 100000));
  v.field("evaluations", c.evaluations, "episodes",
          "episodes per candidate (and per re-evaluation); a candidate's fitness is their mean return",
          Range::closed(1, 1000));
  v.flag("common_random_numbers", c.common_random_numbers,
         "all candidates of a generation share the start states and plant-noise streams");
  v.flag("uncertainty_handling", c.uncertainty_handling,
         "UH-CMA-ES (Hansen et al. 2009): max(2, ceil(lambda/10)) candidates are evaluated again, ranked by their "
         "two ranks' sum, and sigma grows by 1 + 2/(n + 10) when the re-evaluations change the ranking more than "
         "chance");
}

// lambda: population, or the tutorial's default raised to divide eval_every.
int cma_es_population(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout);
// The training episodes of one generation: (lambda + lambda_reev) x evaluations, lambda_reev = 0
// without uncertainty handling.
int cma_es_episodes(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout);
// "/estimator/cmaes/population (lambda = 10, 12 episodes per generation)": what sets that count.
std::string cma_es_episodes_key(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout);
std::unique_ptr<Method> make_cma_es_method(const CoreConfig& core, const CmaEsMethodConfig& c,
                                           const ParamLayout& layout);
// The bytes CMA-ES holds at once for n gains and population lambda: lambda candidates with their
// steps (3 lambda n doubles) and the covariance, its eigenvectors and the decomposition's
// workspace (about 5 n^2 doubles).
double cma_es_state_bytes(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout);
// Checks: lambda >= 2 (ConfigError naming the field).
void validate_cma_es(const CoreConfig& core, const CmaEsMethodConfig& c, const ParamLayout& layout);

// An echo (a config a result file holds) from before cmaes.evaluations and
// cmaes.uncertainty_handling, rewritten as this version echoes what it ran: one episode per
// candidate, none re-evaluated, and a population of 0, which then meant
// protocol.episodes_per_update. Leaves any other echo as it is.
void upgrade_cma_es_echo(Json& echo);

}  // namespace pgbench
