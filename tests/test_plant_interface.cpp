// The plant interface with dimensions other than the cart-pole's: a linear test plant with 3
// states and 2 actions, whose answers are known in closed form, run through the rollout, the
// linearisation, the stability test, the parameter layout and the estimators.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>

#include "estimators/estimator.hpp"
#include "estimators/fd.hpp"
#include "experiment/setup.hpp"
#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"
#include "registry/registry.hpp"
#include "registry/run_config.hpp"
#include "rollout/episode_source.hpp"
#include "rollout/rollout.hpp"

using namespace pgbench;

namespace {

// x' = A x + B u; reward -|x'|^2; the episode ends when |x'_0| > 10. Starts x_k ~ U[-1, 1].
class LinearPlant final : public Plant {
 public:
  LinearPlant() : spec_{{"p", "q", "r"}, {"m", "m", "m"}, {"u", "v"}, {"N", "N"}} {
    a_ << 0.9, 0.1, 0.0, -0.2, 1.1, 0.05, 0.0, 0.3, 0.7;
    b_ << 1.0, 0.0, 0.5, -1.0, 0.0, 2.0;
  }
  const PlantSpec& spec() const override { return spec_; }
  bool noisy() const override { return false; }
  void draw_start(Rng& rng, double* x) const override {
    for (int k = 0; k < 3; ++k) x[k] = rng.uniform(-1.0, 1.0);
  }
  std::size_t step_lanes(BatchState& s, std::size_t n, const double* u, RngLanes*, int, int,
                         const StepOutput& out) const override {
    std::size_t ended = 0;
    const std::size_t stride = s.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double f[2] = {u[i], u[stride + i]};
      out.applied[i] = f[0];
      out.applied[stride + i] = f[1];
      double x[3], y[3];
      for (std::size_t k = 0; k < 3; ++k) x[k] = s.comp(k)[i];
      interval(x, f, y);
      for (std::size_t k = 0; k < 3; ++k) s.comp(k)[i] = y[k];
      out.reward[i] = -(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
      out.ended[i] = std::abs(y[0]) > 10.0 ? 1 : 0;
      ended += out.ended[i];
    }
    return ended;
  }
  void interval(const double* x, const double* f, double* next) const override {
    const Eigen::Vector3d y = a_ * Eigen::Map<const Eigen::Vector3d>(x) + b_ * Eigen::Map<const Eigen::Vector2d>(f);
    for (int k = 0; k < 3; ++k) next[k] = y[k];
  }
  double worst_return(int steps) const override { return -1e6 * steps; }
  std::vector<Level> levels(int) const override { return {absolute_level(-5.0)}; }
  const Eigen::Matrix3d& a() const { return a_; }
  const Eigen::Matrix<double, 3, 2>& b() const { return b_; }

 private:
  PlantSpec spec_;
  Eigen::Matrix3d a_;
  Eigen::Matrix<double, 3, 2> b_;
};

// K (2 x 3) as the layout's row-major gains
Vec gains_of(const Eigen::Matrix<double, 2, 3>& k) {
  Vec g(6);
  for (int a = 0; a < 2; ++a)
    for (int j = 0; j < 3; ++j) g[a * 3 + j] = k(a, j);
  return g;
}

}  // namespace

TEST_CASE("plant_interface: the linearisation of a linear plant is its A and B", "[plant_interface]") {
  const LinearPlant plant;
  const Linearisation lin = linearise(plant);
  REQUIRE(lin.a.rows() == 3);
  REQUIRE(lin.a.cols() == 3);
  REQUIRE(lin.b.rows() == 3);
  REQUIRE(lin.b.cols() == 2);
  CHECK((lin.a - plant.a()).cwiseAbs().maxCoeff() < 1e-8);
  CHECK((lin.b - plant.b()).cwiseAbs().maxCoeff() < 1e-8);
}

TEST_CASE("plant_interface: the closed-loop spectral radius is that of A + B K", "[plant_interface]") {
  const LinearPlant plant;
  Eigen::Matrix<double, 2, 3> k;
  k << -0.3, 0.1, 0.0, 0.05, -0.4, 0.2;
  const Eigen::Matrix3d closed = plant.a() + plant.b() * k;
  const double rho = closed.eigenvalues().cwiseAbs().maxCoeff();
  CHECK(closed_loop_spectral_radius(plant, gains_of(k)) == Approx(rho).epsilon(1e-7));
  CHECK(is_stabilising(plant, gains_of(k)) == (rho < 1.0));
  // no control: A alone has an eigenvalue outside the unit circle
  CHECK(plant.a().eigenvalues().cwiseAbs().maxCoeff() > 1.0);
  CHECK_FALSE(is_stabilising(plant, Vec::Zero(6)));
}

TEST_CASE("plant_interface: a rollout over 3 states and 2 actions follows x' = (A + B K) x", "[plant_interface]") {
  const LinearPlant plant;
  // A + B K is lower triangular with eigenvalues 0.5, 0.5 and 0.8: the episodes run to the end
  Eigen::Matrix<double, 2, 3> k;
  k << -0.4, -0.1, 0.0, -0.4, 0.55, 0.05;
  CHECK(closed_loop_spectral_radius(plant, gains_of(k)) == Approx(0.8).epsilon(1e-7));
  std::vector<EpisodeSpec> specs(3);
  for (std::size_t j = 0; j < specs.size(); ++j) {
    specs[j].gains = gains_of(k);
    specs[j].start = {0.5 - 0.3 * static_cast<double>(j), 0.2, -0.1};
  }
  specs[2].gains = gains_of(Eigen::Matrix<double, 2, 3>::Constant(3.0));  // diverges and ends early
  std::vector<Trajectory> out;
  const int steps = 40;
  rollout(plant, specs, steps, true, out);
  REQUIRE(out.size() == 3);
  for (std::size_t j = 0; j < 2; ++j) {
    const Trajectory& tr = out[j];
    REQUIRE(tr.length == steps);
    REQUIRE(tr.state_dim == 3);
    REQUIRE(tr.action_dim == 2);
    CHECK(tr.states.size() == 3 * (steps + 1));
    CHECK(tr.actions.size() == 2 * steps);
    Eigen::Vector3d x(specs[j].start[0], specs[j].start[1], specs[j].start[2]);
    double ret = 0.0;
    for (std::size_t t = 0; t < static_cast<std::size_t>(steps); ++t) {
      const Eigen::Vector2d u = k * x;
      CHECK(tr.action(t)[0] == Approx(u[0]).margin(1e-12));
      CHECK(tr.action(t)[1] == Approx(u[1]).margin(1e-12));
      CHECK(tr.applied(t)[1] == tr.action(t)[1]);
      x = plant.a() * x + plant.b() * u;
      for (int c = 0; c < 3; ++c) CHECK(tr.state(t + 1)[c] == Approx(x[c]).margin(1e-12));
      CHECK(tr.rewards[t] == Approx(-x.squaredNorm()).margin(1e-12));
      ret += tr.rewards[t];
    }
    CHECK(tr.ret == Approx(ret).margin(1e-9));
    CHECK_FALSE(tr.failed);
  }
  CHECK(out[2].failed);
  CHECK(out[2].length < steps);
  CHECK(std::abs(out[2].state(static_cast<std::size_t>(out[2].length))[0]) > 10.0);
}

TEST_CASE("plant_interface: the exploration of each action is sigma times a standard normal", "[plant_interface]") {
  const LinearPlant plant;
  std::vector<EpisodeSpec> specs(200);
  for (std::size_t j = 0; j < specs.size(); ++j) {
    specs[j].gains = Vec::Zero(6);
    specs[j].sigma = 0.5;
    specs[j].start = {0.0, 0.0, 0.0};
    specs[j].policy_seed = 100 + j;
  }
  std::vector<Trajectory> out;
  rollout(plant, specs, 1, true, out);
  // the first action of each episode is sigma eps with eps ~ N(0, I_2): mean 0, variance sigma^2
  double s[2] = {0.0, 0.0}, ss[2] = {0.0, 0.0}, cross = 0.0;
  for (const auto& tr : out)
    for (int a = 0; a < 2; ++a) {
      s[a] += tr.action(0)[a];
      ss[a] += tr.action(0)[a] * tr.action(0)[a];
      if (a == 1) cross += tr.action(0)[0] * tr.action(0)[1];
    }
  const double n = static_cast<double>(out.size());
  for (int a = 0; a < 2; ++a) {
    CHECK(std::abs(s[a] / n) < 4.0 * 0.5 / std::sqrt(n));                // 4 standard errors
    CHECK(ss[a] / n == Approx(0.25).epsilon(4.0 * std::sqrt(2.0 / n)));  // var of s^2: 2 sigma^4 / n
  }
  CHECK(std::abs(cross / n) < 4.0 * 0.25 / std::sqrt(n));  // the two actions are independent
}

TEST_CASE("plant_interface: the layout and the score over 2 x 3 gains and a learned sigma", "[plant_interface]") {
  const ParamLayout layout{3, 2, true};
  CHECK(layout.gains() == 6);
  CHECK(layout.size() == 7);
  CHECK(layout.sigma_index() == 6);
  // the score of one step against d/dtheta log N(u; K x, sigma^2 I) by central differences
  const Vec gains = (Vec(6) << 0.3, -0.2, 0.1, 0.4, 0.0, -0.5).finished();
  const double sigma = 0.7, x[3] = {0.2, -1.0, 0.5}, u[2] = {0.4, -0.9};
  std::vector<double> g(6, 0.0);
  add_grad_log_gains(layout, gains.data(), sigma, x, u, g.data());
  const double h = 1e-6;
  for (std::size_t c = 0; c < 6; ++c) {
    Vec p = gains, m = gains;
    p[static_cast<Eigen::Index>(c)] += h;
    m[static_cast<Eigen::Index>(c)] -= h;
    const double fd =
        (log_likelihood(layout, p.data(), sigma, x, u) - log_likelihood(layout, m.data(), sigma, x, u)) / (2 * h);
    CHECK(g[c] == Approx(fd).epsilon(1e-6).margin(1e-8));
  }
  const double fds =
      (log_likelihood(layout, gains.data(), sigma + h, x, u) - log_likelihood(layout, gains.data(), sigma - h, x, u)) /
      (2 * h);
  CHECK(grad_log_sigma(layout, gains.data(), sigma, x, u) == Approx(fds).epsilon(1e-6));
}

TEST_CASE("plant_interface: FD recovers the gradient of a linear return over 6 gains", "[plant_interface]") {
  // FD's regression over all 6 gains of a 2 x 3 controller: one step from a common start with
  // reward -|x'|^2 makes J(K) a quadratic in K with a closed-form gradient, and perturbations
  // of 1e-4 make the fit's error of second order negligible
  const LinearPlant plant;
  Config cfg;
  cfg.section<pgbench::FdConfig>("fd").delta_max = 1e-4;
  cfg.section<pgbench::FdConfig>("fd").common_random_numbers = true;
  cfg.protocol.episodes_per_update = 40;
  const ParamLayout layout{3, 2, false};
  const auto est = make_fd_estimator(cfg, cfg.section<FdConfig>("fd"), layout);
  const Vec theta = (Vec(6) << -0.3, 0.1, 0.0, 0.05, -0.4, 0.2).finished();
  const EpisodeSource source(plant, 7, 0, 0);
  const auto specs = est->design(theta, source);
  REQUIRE(specs.size() == 40);
  std::vector<Trajectory> batch;
  rollout(plant, specs, 1, false, batch);
  const GradientEstimate g = est->estimate(theta, specs, batch);
  REQUIRE(g.gradient.size() == 6);
  // closed form: J(K) = -|A x0 + B K x0|^2, dJ/dK = -2 B^T (A x0 + B K x0) x0^T
  const Eigen::Vector3d x0(specs[0].start[0], specs[0].start[1], specs[0].start[2]);
  Eigen::Matrix<double, 2, 3> k;
  for (int a = 0; a < 2; ++a)
    for (int j = 0; j < 3; ++j) k(a, j) = theta[a * 3 + j];
  const Eigen::Vector3d y = plant.a() * x0 + plant.b() * k * x0;
  const Eigen::Matrix<double, 2, 3> grad = -2.0 * plant.b().transpose() * y * x0.transpose();
  for (int a = 0; a < 2; ++a)
    for (int j = 0; j < 3; ++j) CHECK(g.gradient[a * 3 + j] == Approx(grad(a, j)).epsilon(1e-3).margin(1e-6));
}
