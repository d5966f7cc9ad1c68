#include "policy/linear_policy.hpp"

#include <cmath>
#include <numbers>

namespace pgbench {

double log_likelihood(const ParamLayout& l, const double* gains, double sigma, const double* x, const double* u) {
  double ll = 0.0;
  for (std::size_t a = 0; a < l.action_dim; ++a) {
    const double e = (u[a] - policy_mean(gains + a * l.state_dim, x, l.state_dim)) / sigma;
    ll += -0.5 * e * e - std::log(sigma) - 0.5 * std::log(2.0 * std::numbers::pi);
  }
  return ll;
}

}  // namespace pgbench
