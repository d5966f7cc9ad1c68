// Tests of policy/linear_policy: the Gaussian linear policy's likelihood and score functions.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/rng.hpp"
#include "policy/linear_policy.hpp"

// a cart-pole state
using State = std::array<double, 4>;
using Vec4 = Eigen::Matrix<double, 4, 1>;

namespace {

// The cart-pole's policy: one action, four states, sigma not among the parameters.
const pgbench::ParamLayout kLayout{4, 1, false};

Vec4 to_vec(const State& x) { return Vec4(x[0], x[1], x[2], x[3]); }

// The policy functions at one state and action of kLayout.
double mean4(const Vec4& gains, const State& x) { return pgbench::policy_mean(gains.data(), x.data(), 4); }
double loglik4(const Vec4& gains, double sigma, const State& x, double u) {
  return pgbench::log_likelihood(kLayout, gains.data(), sigma, x.data(), &u);
}
Vec4 score_gains4(const Vec4& gains, double sigma, const State& x, double u) {
  Vec4 g = Vec4::Zero();
  pgbench::add_grad_log_gains(kLayout, gains.data(), sigma, x.data(), &u, g.data());
  return g;
}
double score_sigma4(const Vec4& gains, double sigma, const State& x, double u) {
  return pgbench::grad_log_sigma(kLayout, gains.data(), sigma, x.data(), &u);
}

struct Point {
  Vec4 gains;
  double sigma;
  State x;
  double u;
};

Point random_point(pgbench::Rng& r) {
  Point p;
  // braced lists fix the order of the draws (function arguments would not)
  const State g{r.uniform(-40.0, 40.0), r.uniform(-10.0, 10.0), r.uniform(-3.0, 3.0), r.uniform(-6.0, 6.0)};
  p.gains = to_vec(g);
  p.sigma = r.uniform(0.2, 3.0);
  p.x = {r.uniform(-0.7, 0.7), r.uniform(-2.0, 2.0), r.uniform(-2.4, 2.4), r.uniform(-2.0, 2.0)};
  p.u = mean4(p.gains, p.x) + p.sigma * r.normal();
  return p;
}

}  // namespace

TEST_CASE("linear_policy: mean and log-likelihood of a known point", "[linear_policy]") {
  const Vec4 g(1.0, 2.0, 3.0, 4.0);
  const State x{0.5, -1.0, 2.0, 0.25};
  CHECK(mean4(g, x) == Approx(0.5 - 2.0 + 6.0 + 1.0));
  // log N(u; 5.5, 2^2) at u = 6.5: -0.5 * 0.25 - log 2 - 0.5 log(2 pi)
  CHECK(loglik4(g, 2.0, x, 6.5) ==
        Approx(-0.125 - std::log(2.0) - 0.5 * std::log(2.0 * std::numbers::pi)).epsilon(1e-14));
  // the density integrates to one (trapezoidal rule over +-10 sigma)
  double integral = 0.0;
  const double h = 0.001;
  for (int k = -20000; k <= 20000; ++k) integral += h * std::exp(loglik4(g, 2.0, x, 5.5 + h * k));
  CHECK(integral == Approx(1.0).epsilon(1e-9));
}

TEST_CASE("linear_policy: grad_log_gains matches central finite differences", "[linear_policy]") {
  pgbench::Rng r(8);
  for (int trial = 0; trial < 100; ++trial) {
    const Point p = random_point(r);
    const Vec4 g = score_gains4(p.gains, p.sigma, p.x, p.u);
    for (int j = 0; j < 4; ++j) {
      const double h = 1e-5;
      Vec4 plus = p.gains, minus = p.gains;
      plus[j] += h;
      minus[j] -= h;
      const double fd = (loglik4(plus, p.sigma, p.x, p.u) - loglik4(minus, p.sigma, p.x, p.u)) / (2.0 * h);
      INFO("trial " << trial << ", gain " << j);
      CHECK(g[j] == Approx(fd).epsilon(1e-5).margin(1e-6));
    }
  }
}

TEST_CASE("linear_policy: grad_log_sigma matches central finite differences", "[linear_policy]") {
  pgbench::Rng r(9);
  for (int trial = 0; trial < 100; ++trial) {
    const Point p = random_point(r);
    const double h = 1e-6;
    const double fd = (loglik4(p.gains, p.sigma + h, p.x, p.u) - loglik4(p.gains, p.sigma - h, p.x, p.u)) / (2.0 * h);
    INFO("trial " << trial);
    CHECK(score_sigma4(p.gains, p.sigma, p.x, p.u) == Approx(fd).epsilon(1e-5).margin(1e-6));
  }
}

TEST_CASE("linear_policy: the score has zero mean and the Fisher information as covariance", "[linear_policy]") {
  pgbench::Rng r(10);
  const Vec4 gains(30.61, 7.77, 0.45, 1.72);
  const State x{0.3, -1.2, 0.8, 0.5};
  const double sigma = 0.7;
  const double mean = mean4(gains, x);
  const int n = 100000;
  Vec4 sum = Vec4::Zero();
  double sum_sigma = 0.0, sum_sq0 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = mean + sigma * r.normal();
    const Vec4 g = score_gains4(gains, sigma, x, u);
    sum += g;
    sum_sq0 += g[0] * g[0];
    sum_sigma += score_sigma4(gains, sigma, x, u);
  }
  const double dn = static_cast<double>(n);
  for (int j = 0; j < 4; ++j) {
    // sd of one score component: |x_j| / sigma
    const double se = std::abs(x[static_cast<std::size_t>(j)]) / sigma / std::sqrt(dn);
    INFO("gain " << j);
    CHECK(std::abs(sum[j] / dn) < 5.0 * se);
  }
  // d/dsigma score: variance 2 / sigma^2
  CHECK(std::abs(sum_sigma / dn) < 5.0 * std::sqrt(2.0) / sigma / std::sqrt(dn));
  // E[score_0^2] = x_0^2 / sigma^2 (Fisher information), relative se sqrt(2 / n)
  CHECK(sum_sq0 / dn == Approx(x[0] * x[0] / (sigma * sigma)).epsilon(5.0 * std::sqrt(2.0 / dn)));

  // at the mean the score vanishes; one sigma off it is x / sigma
  CHECK(score_gains4(gains, sigma, x, mean).isZero());
  const Vec4 one_off = score_gains4(gains, sigma, x, mean + sigma);
  for (int j = 0; j < 4; ++j) CHECK(one_off[j] == Approx(x[static_cast<std::size_t>(j)] / sigma));
  CHECK(score_sigma4(gains, sigma, x, mean + sigma) == Approx(0.0).margin(1e-12));
  CHECK(score_sigma4(gains, sigma, x, mean) == Approx(-1.0 / sigma));
}
