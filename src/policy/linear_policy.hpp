#pragma once
// The linear policy u = theta^T x + eps, eps ~ N(0, sigma^2) (eps = 0 for a deterministic
// policy). The plant receives the clipped force; the likelihood is that of the sampled,
// unclipped action u.
#include <Eigen/Core>

#include "plant/plant.hpp"

namespace pgbench {

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Vec = Eigen::VectorXd;

inline Vec4 to_vec(const State& x) { return Vec4(x[0], x[1], x[2], x[3]); }

inline double policy_mean(const Vec4& gains, const State& x) {
  return gains[0] * x[0] + gains[1] * x[1] + gains[2] * x[2] + gains[3] * x[3];
}

// d/dtheta log N(u; theta^T x, sigma^2) = (u - theta^T x) x / sigma^2
inline Vec4 grad_log_gains(const Vec4& gains, double sigma, const State& x, double u) {
  return ((u - policy_mean(gains, x)) / (sigma * sigma)) * to_vec(x);
}

// d/dsigma log N(u; theta^T x, sigma^2) = ((u - theta^T x)^2 - sigma^2) / sigma^3
inline double grad_log_sigma(const Vec4& gains, double sigma, const State& x, double u) {
  const double e = u - policy_mean(gains, x);
  return (e * e - sigma * sigma) / (sigma * sigma * sigma);
}

// log N(u; theta^T x, sigma^2)
double log_likelihood(const Vec4& gains, double sigma, const State& x, double u);

}  // namespace pgbench
