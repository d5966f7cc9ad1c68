#include "policy/linear_policy.hpp"

#include <cmath>
#include <numbers>

namespace pgbench {

double log_likelihood(const Vec4& gains, double sigma, const State& x, double u) {
  const double e = (u - policy_mean(gains, x)) / sigma;
  return -0.5 * e * e - std::log(sigma) - 0.5 * std::log(2.0 * std::numbers::pi);
}

}  // namespace pgbench
