// Tests of plant/cart_pole: the Appendix VI dynamics, their RK4 integration, judging of states,
// force clipping, step rewards and the noisy plant.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/rng.hpp"
#include "plant/cart_pole.hpp"
#include "plant/cart_pole_config.hpp"
#include "plant/plant.hpp"
#include "registry/run_config.hpp"

using pgbench::BatchState;
using pgbench::CartPole;
using pgbench::CartPoleConfig;
using pgbench::Region;
using pgbench::StartConfig;
// the cart-pole's own fixed-size state, as its scalar functions take it
using State = pgbench::CartPoleState;

namespace {

// A plant with none of the paper's values, so that swapped parameters show up.
CartPoleConfig odd_plant() {
  CartPoleConfig p;
  p.mass_cart = 2.0;
  p.mass_pole = 0.5;
  p.half_length = 0.8;
  p.gravity = 9.0;
  return p;
}

// Lane i of a cart-pole batch as the cart-pole's fixed-size state.
State lane(const BatchState& s, std::size_t i) {
  const pgbench::State x = s.get(i);
  REQUIRE(x.size() == 4);
  return {x[0], x[1], x[2], x[3]};
}

// Buffers of the outputs of one step_lanes call for n lanes.
struct StepBuffers {
  std::vector<double> applied, reward;
  std::vector<std::uint64_t> ended;
  explicit StepBuffers(std::size_t n) : applied(n), reward(n), ended(n) {}
  pgbench::StepOutput out() { return {applied.data(), reward.data(), ended.data()}; }
};

double max_abs_diff(const State& a, const State& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// Integrates with `steps` RK4 steps of length T / steps under a constant force.
State integrate(const CartPoleConfig& p, State x, double f, double T, int steps) {
  const double h = T / steps;
  for (int k = 0; k < steps; ++k) x = pgbench::cart_pole_rk4(p, x, f, h);
  return x;
}

// The linearisation at the upright rest state, derived by hand from the Appendix VI equations
// at theta = 0, omega = 0 (sin th ~ th, cos th ~ 1, omega^2 terms vanish):
//   ddth = (g (mc + mp) th - F) / D,  D = l (4/3 (mc + mp) - mp)
//   ddx  = (F - mp l ddth) / (mc + mp)
struct Linear {
  std::array<std::array<double, 4>, 4> A{};
  std::array<double, 4> B{};
  explicit Linear(const CartPoleConfig& p) {
    const double m = p.mass_cart + p.mass_pole;
    const double D = p.half_length * (4.0 / 3.0 * m - p.mass_pole);
    A[0][1] = 1.0;
    A[1][0] = p.gravity * m / D;
    A[2][3] = 1.0;
    A[3][0] = -p.mass_pole * p.half_length * p.gravity / D;
    B[1] = -1.0 / D;
    B[3] = (1.0 + p.mass_pole * p.half_length / D) / m;
  }
  State apply(const State& x, double f) const {
    State y{};
    for (std::size_t i = 0; i < 4; ++i) {
      y[i] = B[i] * f;
      for (std::size_t j = 0; j < 4; ++j) y[i] += A[i][j] * x[j];
    }
    return y;
  }
};

// The accelerations from the Euler-Lagrange equations of a cart with a uniform rod (centre of
// mass at (x + l sin th, l cos th), inertia about it mp l^2 / 3), solved as a 2x2 system:
//   (mc + mp) ddx + mp l cos(th) ddth = F + mp l sin(th) omega^2
//   cos(th) ddx + 4/3 l ddth          = g sin(th)
State lagrange_derivative(const CartPoleConfig& p, const State& x, double f) {
  const double s = std::sin(x[0]), c = std::cos(x[0]);
  const double m = p.mass_cart + p.mass_pole, l = p.half_length;
  const double a11 = m, a12 = p.mass_pole * l * c, a21 = c, a22 = 4.0 / 3.0 * l;
  const double b1 = f + p.mass_pole * l * s * x[1] * x[1], b2 = p.gravity * s;
  const double det = a11 * a22 - a12 * a21;
  const double ddx = (b1 * a22 - a12 * b2) / det;
  const double ddth = (a11 * b2 - a21 * b1) / det;
  return {x[1], ddth, x[3], ddx};
}

double momentum(const CartPoleConfig& p, const State& x) {
  return (p.mass_cart + p.mass_pole) * x[3] + p.mass_pole * p.half_length * std::cos(x[0]) * x[1];
}

}  // namespace

TEST_CASE("cart_pole: derivative matches the analytic linearisation at upright", "[cart_pole]") {
  for (const CartPoleConfig& p : {CartPoleConfig{}, odd_plant()}) {
    const Linear lin(p);
    // each column of A and B on its own
    const double eps = 1e-6;
    for (std::size_t j = 0; j < 4; ++j) {
      State x{};
      x[j] = eps;
      const State d = pgbench::cart_pole_derivative(p, x, 0.0);
      const State e = lin.apply(x, 0.0);
      for (std::size_t i = 0; i < 4; ++i) {
        INFO("column " << j << ", row " << i);
        CHECK(d[i] == Approx(e[i]).epsilon(1e-6).margin(1e-12 * eps));
      }
    }
    {
      const State d = pgbench::cart_pole_derivative(p, State{}, eps);
      const State e = lin.apply(State{}, eps);
      for (std::size_t i = 0; i < 4; ++i) {
        INFO("B row " << i);
        CHECK(d[i] == Approx(e[i]).epsilon(1e-6).margin(1e-12 * eps));
      }
    }
    // a random small state and force, all components at once
    pgbench::Rng r(11);
    for (int trial = 0; trial < 20; ++trial) {
      State x{};
      for (auto& v : x) v = 1e-4 * r.uniform(-1.0, 1.0);
      const double f = 1e-4 * r.uniform(-1.0, 1.0);
      const State d = pgbench::cart_pole_derivative(p, x, f);
      const State e = lin.apply(x, f);
      for (std::size_t i = 0; i < 4; ++i) {
        INFO("trial " << trial << ", component " << i);
        CHECK(d[i] == Approx(e[i]).epsilon(1e-6).margin(1e-15));
      }
    }
  }
  // the paper's plant, numerically: ddth = 15.79 th - 1.463 F, ddx = 0.9756 F - 0.7179 th
  const Linear lin(CartPoleConfig{});
  CHECK(lin.A[1][0] == Approx(9.81 * 1.1 / (0.5 * (4.0 / 3.0 * 1.1 - 0.1))));
  CHECK(lin.A[1][0] == Approx(15.7903).epsilon(1e-4));
  CHECK(lin.B[1] == Approx(-1.46341).epsilon(1e-4));
}

TEST_CASE("cart_pole: derivative equals the Euler-Lagrange equations at large states", "[cart_pole]") {
  pgbench::Rng r(12);
  for (const CartPoleConfig& p : {CartPoleConfig{}, odd_plant()}) {
    for (int trial = 0; trial < 200; ++trial) {
      const State x{r.uniform(-3.0, 3.0), r.uniform(-8.0, 8.0), r.uniform(-2.0, 2.0), r.uniform(-5.0, 5.0)};
      const double f = r.uniform(-20.0, 20.0);
      const State d = pgbench::cart_pole_derivative(p, x, f);
      const State e = lagrange_derivative(p, x, f);
      for (std::size_t i = 0; i < 4; ++i) {
        INFO("trial " << trial << ", component " << i);
        CHECK(d[i] == Approx(e[i]).epsilon(1e-12).margin(1e-12));
      }
    }
  }
}

TEST_CASE("cart_pole: positive force gives negative angular and positive cart acceleration", "[cart_pole]") {
  const CartPoleConfig p;
  const State d = pgbench::cart_pole_derivative(p, State{}, 1.0);
  CHECK(d[1] < 0.0);
  CHECK(d[3] > 0.0);
  const State dn = pgbench::cart_pole_derivative(p, State{}, -1.0);
  CHECK(dn[1] > 0.0);
  CHECK(dn[3] < 0.0);
  // gravity tips a positive angle further (unstable upright equilibrium)
  const State g = pgbench::cart_pole_derivative(p, State{0.1, 0.0, 0.0, 0.0}, 0.0);
  CHECK(g[1] > 0.0);
  // the upright rest state is an equilibrium
  const State z = pgbench::cart_pole_derivative(p, State{}, 0.0);
  for (double v : z) CHECK(v == 0.0);
  // the first and third components are the velocities
  const State v = pgbench::cart_pole_derivative(p, State{0.0, 0.7, 0.0, -1.3}, 0.0);
  CHECK(v[0] == 0.7);
  CHECK(v[2] == -1.3);
  // after one control interval under a positive force the pole leans negative, the cart moves right
  const State y = pgbench::cart_pole_interval(p, State{}, 5.0);
  CHECK(y[0] < 0.0);
  CHECK(y[1] < 0.0);
  CHECK(y[2] > 0.0);
  CHECK(y[3] > 0.0);
}

TEST_CASE("cart_pole: unforced motion conserves energy and horizontal momentum", "[cart_pole]") {
  CartPoleConfig p;
  p.rk4_substeps = 10;
  State x{0.3, 0.0, 0.0, 0.0};
  const double e0 = pgbench::cart_pole_energy(p, x);
  const double p0 = momentum(p, x);
  CHECK(e0 == Approx(0.1 * 9.81 * 0.5 * std::cos(0.3)));
  double max_drift = 0.0, max_mom = 0.0;
  for (int t = 0; t < 50; ++t) {  // 1 s
    x = pgbench::cart_pole_interval(p, x, 0.0);
    max_drift = std::max(max_drift, std::abs(pgbench::cart_pole_energy(p, x) - e0) / std::abs(e0));
    max_mom = std::max(max_mom, std::abs(momentum(p, x) - p0));
  }
  // the pole has really fallen (the test is not trivially satisfied at rest)
  CHECK(std::abs(x[0]) > 1.0);
  CHECK(max_drift < 1e-6);
  CHECK(max_mom < 1e-9);
}

TEST_CASE("cart_pole: under a constant force the energy grows by the work F dx", "[cart_pole]") {
  CartPoleConfig p;
  p.rk4_substeps = 10;
  const double f = 4.0;
  State x{0.2, -0.5, 0.1, 0.3};
  const double e0 = pgbench::cart_pole_energy(p, x);
  const double x0 = x[2];
  for (int t = 0; t < 25; ++t) x = pgbench::cart_pole_interval(p, x, f);
  const double work = f * (x[2] - x0);
  CHECK(std::abs(work) > 0.1);
  CHECK(pgbench::cart_pole_energy(p, x) - e0 == Approx(work).epsilon(1e-6));
}

TEST_CASE("cart_pole: RK4 converges with fourth order", "[cart_pole]") {
  const CartPoleConfig p = odd_plant();
  const State x0{0.3, 0.5, 0.1, -0.2};
  const double f = 3.0, T = 1.0;
  const State ref = integrate(p, x0, f, T, 5120);
  std::array<double, 3> err{};
  for (std::size_t k = 0; k < 3; ++k) err[k] = max_abs_diff(integrate(p, x0, f, T, 20 << k), ref);
  const double order1 = std::log2(err[0] / err[1]);
  const double order2 = std::log2(err[1] / err[2]);
  INFO("errors " << err[0] << ", " << err[1] << ", " << err[2] << "; orders " << order1 << ", " << order2);
  CHECK(err[2] > 1e-12);  // well above round-off, so the ratios are meaningful
  CHECK(order1 > 3.5);
  CHECK(order1 < 4.5);
  CHECK(order2 > 3.5);
  CHECK(order2 < 4.5);
}

TEST_CASE("cart_pole: one interval is rk4_substeps RK4 steps of dt / rk4_substeps", "[cart_pole]") {
  CartPoleConfig p;
  const State x{0.1, -0.2, 0.3, 0.4};
  CHECK(pgbench::cart_pole_interval(p, x, 2.0) == pgbench::cart_pole_rk4(p, x, 2.0, 0.02));
  p.rk4_substeps = 4;
  State y = x;
  for (int k = 0; k < 4; ++k) y = pgbench::cart_pole_rk4(p, y, 2.0, 0.005);
  CHECK(max_abs_diff(pgbench::cart_pole_interval(p, x, 2.0), y) < 1e-15);
  // without gravity and force a resting pole stays put while the cart coasts
  p.gravity = 0.0;
  const State c = pgbench::cart_pole_interval(p, State{0.2, 0.0, 1.0, 0.5}, 0.0);
  CHECK(c[0] == Approx(0.2).margin(1e-15));
  CHECK(c[1] == Approx(0.0).margin(1e-15));
  CHECK(c[2] == Approx(1.0 + 0.5 * 0.02).epsilon(1e-14));
  CHECK(c[3] == Approx(0.5).epsilon(1e-14));
}

TEST_CASE("cart_pole: judge_lanes (vectorised) judges every lane as judge does", "[cart_pole]") {
  const CartPole plant{CartPoleConfig{}};
  const double up = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> values = {0.0,
                                      -0.0,
                                      0.05,
                                      -0.05,
                                      std::nextafter(0.05, up),
                                      0.3,
                                      0.7,
                                      -0.7,
                                      std::nextafter(0.7, up),
                                      2.4,
                                      -2.4,
                                      std::nextafter(2.4, up),
                                      3.0,
                                      nan,
                                      up,
                                      -up};
  // every pair of angle and position, 256 lanes: several vectors and a ragged end
  BatchState s(4, values.size() * values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    for (std::size_t j = 0; j < values.size(); ++j)
      s.set(i * values.size() + j, State{values[i], 1.0, values[j], -1.0}.data());
  for (std::size_t n : {s.size(), s.size() - 3}) {
    std::vector<Region> out(n, Region::kOther);
    plant.judge_lanes(s, n, out.data());
    int differ = 0;
    for (std::size_t k = 0; k < n; ++k) differ += out[k] == plant.judge(lane(s, k)) ? 0 : 1;
    CHECK(differ == 0);
  }
}

TEST_CASE("cart_pole: judge boundaries of failure and target", "[cart_pole]") {
  const CartPole plant{CartPoleConfig{}};
  const double up = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto judge = [&](double a, double q) { return plant.judge(State{a, 0.0, q, 0.0}); };

  // failure: |angle| > 0.7 or |position| > 2.4; the bounds themselves are allowed
  CHECK(judge(0.7, 0.0) == Region::kOther);
  CHECK(judge(-0.7, 0.0) == Region::kOther);
  CHECK(judge(std::nextafter(0.7, up), 0.0) == Region::kFailed);
  CHECK(judge(-std::nextafter(0.7, up), 0.0) == Region::kFailed);
  CHECK(judge(0.0, 2.4) == Region::kOther);
  CHECK(judge(0.0, -2.4) == Region::kOther);
  CHECK(judge(0.0, std::nextafter(2.4, up)) == Region::kFailed);
  CHECK(judge(0.0, -std::nextafter(2.4, up)) == Region::kFailed);
  CHECK(judge(0.7, 2.4) == Region::kOther);
  CHECK(judge(3.0, 0.0) == Region::kFailed);

  // target: |angle| <= 0.05 and |position| <= 0.05
  CHECK(judge(0.05, 0.05) == Region::kTarget);
  CHECK(judge(-0.05, -0.05) == Region::kTarget);
  CHECK(judge(0.0, 0.0) == Region::kTarget);
  CHECK(judge(std::nextafter(0.05, up), 0.0) == Region::kOther);
  CHECK(judge(0.0, std::nextafter(0.05, up)) == Region::kOther);
  CHECK(judge(0.05, 0.3) == Region::kOther);
  CHECK(judge(0.3, 0.05) == Region::kOther);
  // velocities do not enter the judgement
  CHECK(plant.judge(State{0.0, 50.0, 0.0, -50.0}) == Region::kTarget);
  CHECK(plant.judge(State{0.6, -50.0, 2.0, 50.0}) == Region::kOther);

  // non-finite states are failed
  CHECK(judge(nan, 0.0) == Region::kFailed);
  CHECK(judge(0.0, nan) == Region::kFailed);
  CHECK(judge(up, 0.0) == Region::kFailed);
  CHECK(judge(0.0, -up) == Region::kFailed);

  // the thresholds come from the config
  CartPoleConfig q;
  q.fail_angle = 0.3;
  q.fail_position = 1.0;
  q.target_angle = 0.1;
  q.target_position = 0.2;
  const CartPole other{q};
  CHECK(other.judge(State{0.31, 0.0, 0.0, 0.0}) == Region::kFailed);
  CHECK(other.judge(State{0.0, 0.0, 1.01, 0.0}) == Region::kFailed);
  CHECK(other.judge(State{0.1, 0.0, 0.2, 0.0}) == Region::kTarget);
  CHECK(other.judge(State{0.11, 0.0, 0.0, 0.0}) == Region::kOther);
}

TEST_CASE("cart_pole: applied_force clips to the force limit unless disabled", "[cart_pole]") {
  CartPoleConfig p;
  const CartPole clipped{p};
  CHECK(clipped.applied_force(3.3) == 3.3);
  CHECK(clipped.applied_force(-9.99) == -9.99);
  CHECK(clipped.applied_force(10.0) == 10.0);
  CHECK(clipped.applied_force(10.5) == 10.0);
  CHECK(clipped.applied_force(-1e6) == -10.0);
  CHECK(clipped.applied_force(0.0) == 0.0);

  p.force_limit = 2.5;
  CHECK(CartPole{p}.applied_force(3.0) == 2.5);
  CHECK(CartPole{p}.applied_force(-3.0) == -2.5);

  p.clip_force = false;
  const CartPole unbounded{p};
  CHECK(unbounded.applied_force(15.0) == 15.0);
  CHECK(unbounded.applied_force(-1e6) == -1e6);
  CHECK(unbounded.applied_force(0.25) == 0.25);
}

TEST_CASE("cart_pole: step_reward values", "[cart_pole]") {
  const int n = 200;
  CHECK(pgbench::step_reward(Region::kFailed, 0, n) == -400.0);
  CHECK(pgbench::step_reward(Region::kFailed, n - 1, n) == -2.0);
  CHECK(pgbench::step_reward(Region::kFailed, 57, n) == -2.0 * (n - 57));
  CHECK(pgbench::step_reward(Region::kTarget, 0, n) == 0.0);
  CHECK(pgbench::step_reward(Region::kTarget, n - 1, n) == 0.0);
  CHECK(pgbench::step_reward(Region::kOther, 0, n) == -1.0);
  CHECK(pgbench::step_reward(Region::kOther, n - 1, n) == -1.0);
  // failing at step t costs exactly as much as staying outside the target for all remaining
  // steps, plus the same again
  CHECK(pgbench::step_reward(Region::kFailed, 10, 500) ==
        2.0 * (500 - 10) * pgbench::step_reward(Region::kOther, 10, 500));
}

TEST_CASE("cart_pole: deterministic step equals cart_pole_interval", "[cart_pole]") {
  CartPoleConfig p;
  p.rk4_substeps = 3;
  const CartPole plant{p};
  CHECK_FALSE(plant.noisy());
  const std::size_t n = 5;
  // step_lanes steps the dense prefix [0, running) of the batch; the lanes behind it are not
  // running and must be left alone
  const std::size_t running = 3;
  BatchState s(4, n);
  std::vector<State> x0(n);
  std::vector<double> force(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double k = static_cast<double>(i);
    x0[i] = {0.1 * k - 0.2, 0.3 - 0.1 * k, 0.5 * k - 1.0, 0.2 * k};
    force[i] = 2.0 * k - 4.0;  // within the force limit: applied as commanded
    s.set(i, x0[i].data());
  }
  pgbench::RngLanes noise(n);
  for (std::size_t i = 0; i < n; ++i) noise.set(i, pgbench::Rng(i + 1));
  StepBuffers buf(n);
  plant.step_lanes(s, running, force.data(), &noise, 0, 200, buf.out());
  for (std::size_t i = 0; i < n; ++i) {
    INFO("episode " << i);
    if (i < running)  // the batched kernel: to a few ulp (tests/test_batch_kernel.cpp)
      CHECK(max_abs_diff(lane(s, i), pgbench::cart_pole_interval(p, x0[i], force[i])) < 1e-14);
    else
      CHECK(lane(s, i) == x0[i]);  // lanes that are not running are left alone
  }
  for (std::size_t i = 0; i < running; ++i) CHECK(buf.applied[i] == force[i]);
  // the plant-noise streams were not consumed by the deterministic plant
  for (std::size_t i = 0; i < n; ++i) CHECK(noise.get(i).next_u64() == pgbench::Rng(i + 1).next_u64());
  // the scalar reference kernel is cart_pole_interval exactly
  p.kernel = "scalar";
  const CartPole reference{p};
  for (std::size_t i = 0; i < n; ++i) s.set(i, x0[i].data());
  reference.step_lanes(s, running, force.data(), &noise, 0, 200, buf.out());
  for (std::size_t i = 0; i < n; ++i)
    CHECK(lane(s, i) == (i < running ? pgbench::cart_pole_interval(p, x0[i], force[i]) : x0[i]));
}

TEST_CASE("cart_pole: plant noise has std noise_level * s_i per component", "[cart_pole]") {
  CartPoleConfig p;
  p.noise_level = 0.1;
  const CartPole plant{p};
  CHECK(plant.noisy());
  const std::size_t n = 20000;
  const State x0{0.05, -0.3, 0.4, 0.1};
  const double f = 1.5;
  const State clean = pgbench::cart_pole_interval(p, x0, f);
  BatchState s(4, n);
  for (std::size_t i = 0; i < n; ++i) s.set(i, x0.data());
  std::vector<double> force(n, f);
  pgbench::RngLanes noise(n);
  for (std::size_t i = 0; i < n; ++i)
    noise.set(i, pgbench::Rng(pgbench::derive_seed(99, {pgbench::kStreamTestNoise, i})));
  StepBuffers buf(n);
  plant.step_lanes(s, n, force.data(), &noise, 0, 200, buf.out());

  std::array<double, 4> sum{}, sum2{};
  double cross01 = 0.0, cross23 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const State x = lane(s, i);
    State d{};
    for (std::size_t k = 0; k < 4; ++k) {
      d[k] = x[k] - clean[k];
      sum[k] += d[k];
      sum2[k] += d[k] * d[k];
    }
    cross01 += d[0] * d[1];
    cross23 += d[2] * d[3];
  }
  const double dn = static_cast<double>(n);
  for (std::size_t k = 0; k < 4; ++k) {
    const double expected = p.noise_level * p.noise_std_factors[k];
    const double mean = sum[k] / dn;
    const double sd = std::sqrt(sum2[k] / dn - mean * mean);
    INFO("component " << k << ": sd " << sd << ", expected " << expected);
    CHECK(std::abs(mean) < 5.0 * expected / std::sqrt(dn));
    CHECK(sd == Approx(expected).epsilon(0.03));
  }
  // the components' noises are independent
  CHECK(std::abs(cross01 / dn) < 5.0 * 0.05 * 0.2 / std::sqrt(dn));
  CHECK(std::abs(cross23 / dn) < 5.0 * 0.2 * 0.2 / std::sqrt(dn));

  // the same streams reproduce the same noisy states
  BatchState s2(4, 3);
  pgbench::RngLanes noise2(3);
  for (std::size_t i = 0; i < 3; ++i) {
    s2.set(i, x0.data());
    noise2.set(i, pgbench::Rng(pgbench::derive_seed(99, {pgbench::kStreamTestNoise, i})));
  }
  StepBuffers buf2(3);
  plant.step_lanes(s2, 3, force.data(), &noise2, 0, 200, buf2.out());
  for (std::size_t i = 0; i < 3; ++i) CHECK(s2.get(i) == s.get(i));
}
