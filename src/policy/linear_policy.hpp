#pragma once
// The linear policy u = K x + eps over a plant's dimensions: K has action_dim rows and
// state_dim columns, eps ~ N(0, sigma^2 I) (eps = 0 for a deterministic policy). The plant
// receives the applied (e.g. clipped) action; the likelihood is that of the sampled u.
// A parameter vector holds K row-major (gain (a, j) at a * state_dim + j), then sigma when the
// policy learns it; ParamLayout is the one place that says so.
#include <Eigen/Core>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace pgbench {

using Vec = Eigen::VectorXd;

// Whether two vectors hold the same bits (a policy is a pure function of its gains' bits: the
// test reuse of learn.cpp, the settled sets of rollout.cpp)
inline bool bitwise_equal(const Vec& a, const Vec& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}

struct ParamLayout {
  std::size_t state_dim = 0;
  std::size_t action_dim = 1;
  bool learn_sigma = false;

  std::size_t gains() const { return state_dim * action_dim; }
  // gains, then sigma when it is learned
  std::size_t size() const { return gains() + (learn_sigma ? 1 : 0); }
  std::size_t sigma_index() const { return gains(); }
  Eigen::Index sigma_index_i() const { return static_cast<Eigen::Index>(gains()); }
  Eigen::Index gains_i() const { return static_cast<Eigen::Index>(gains()); }
  Eigen::Index state_dim_i() const { return static_cast<Eigen::Index>(state_dim); }
  Eigen::Index size_i() const { return static_cast<Eigen::Index>(size()); }

  // the gains of a parameter vector, and its sigma (`fixed_sigma` when it holds none)
  Vec gains_of(const Vec& params) const { return params.head(gains_i()); }
  double sigma_of(const Vec& params, double fixed_sigma) const {
    return params.size() > gains_i() ? params[gains_i()] : fixed_sigma;
  }
  // gains and, when learned, sigma as one parameter vector
  Vec params(const Vec& gains, double sigma) const {
    Vec p(size_i());
    p.head(gains_i()) = gains;
    if (learn_sigma) p[gains_i()] = sigma;
    return p;
  }
};

// u_a = sum_j K(a, j) x_j, summed in order j = 0, 1, ...
inline double policy_mean(const double* gains_row, const double* x, std::size_t n) {
  double u = gains_row[0] * x[0];
  for (std::size_t j = 1; j < n; ++j) u = u + gains_row[j] * x[j];
  return u;
}

// d/dK log N(u; K x, sigma^2 I): row a is (u_a - K_a x) x^T / sigma^2, added into `out`
// (layout.gains() entries)
inline void add_grad_log_gains(const ParamLayout& l, const double* gains, double sigma, const double* x,
                               const double* u, double* out) {
  const std::size_t n = l.state_dim;
  for (std::size_t a = 0; a < l.action_dim; ++a) {
    const double c = (u[a] - policy_mean(gains + a * n, x, n)) / (sigma * sigma);
    for (std::size_t j = 0; j < n; ++j) out[a * n + j] += c * x[j];
  }
}

// The same for one action and N states known at compile time (the loops unroll): row 0 of
// add_grad_log_gains.
template <std::size_t N>
inline void add_grad_log_gains_one_action(const double* gains, double sigma, const double* x, double u, double* out) {
  const double c = (u - policy_mean(gains, x, N)) / (sigma * sigma);
  for (std::size_t j = 0; j < N; ++j) out[j] += c * x[j];
}

// d/dsigma log N(u; K x, sigma^2 I) = sum_a ((u_a - K_a x)^2 - sigma^2) / sigma^3
inline double grad_log_sigma(const ParamLayout& l, const double* gains, double sigma, const double* x,
                             const double* u) {
  const std::size_t n = l.state_dim;
  double g = 0.0;
  for (std::size_t a = 0; a < l.action_dim; ++a) {
    const double e = u[a] - policy_mean(gains + a * n, x, n);
    const double ga = (e * e - sigma * sigma) / (sigma * sigma * sigma);
    g = a == 0 ? ga : g + ga;
  }
  return g;
}

// log N(u; K x, sigma^2 I)
double log_likelihood(const ParamLayout& l, const double* gains, double sigma, const double* x, const double* u);

}  // namespace pgbench
