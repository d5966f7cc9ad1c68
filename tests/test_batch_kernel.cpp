// Tests of the batched plant path (plant/sincos.hpp, plant/cart_pole_batch.cpp, the packed lanes
// of rollout/rollout) against the scalar reference (cart_pole_interval with std::sin/cos).
// The tolerances are those stated in docs/performance.md.
#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "core/rng.hpp"
#include "experiment/evaluate.hpp"
#include "experiment/learn.hpp"
#include "experiment/setup.hpp"
#include "plant/cart_pole.hpp"
#include "plant/cart_pole_config.hpp"
#include "plant/sincos.hpp"
#include "registry/registry.hpp"
#include "registry/run_config.hpp"
#include "rollout/rollout.hpp"

using pgbench::BatchState;
using pgbench::CartPole;
using pgbench::CartPoleConfig;
using pgbench::Config;
using pgbench::EpisodeSpec;
using pgbench::StartConfig;
using pgbench::Trajectory;
// the cart-pole's own fixed-size state, as its scalar functions take it
using State = pgbench::CartPoleState;
using Vec4 = Eigen::Matrix<double, 4, 1>;

namespace {

// distance of b from a in units in the last place of a
double ulps(double a, double b) {
  if (a == b) return 0.0;
  const double ulp = std::nextafter(std::abs(a), std::numeric_limits<double>::infinity()) - std::abs(a);
  return std::abs(a - b) / ulp;
}

CartPoleConfig scalar_config(CartPoleConfig p = {}) {
  p.kernel = "scalar";
  return p;
}

// A cart-pole state stored at x[0 .. 4).
State at(const double* x) { return {x[0], x[1], x[2], x[3]}; }

// One interval of the batched kernel for lanes [0, xs.size()).
std::vector<State> kernel_step(const CartPoleConfig& p, const std::vector<State>& xs, const std::vector<double>& f) {
  BatchState s(4, xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) s.set(i, xs[i].data());
  pgbench::cart_pole_step_lanes(p, xs.size(), s.comp(0), s.comp(1), s.comp(2), s.comp(3), f.data());
  std::vector<State> out(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) out[i] = at(s.get(i).data());
  return out;
}

double max_rel_diff(const State& a, const State& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]) / std::max(1.0, std::abs(a[k])));
  return d;
}

}  // namespace

TEST_CASE("batch: sincos_poly is within 1 ulp of std::sin and std::cos on |x| <= 0.7, 2 ulp on |x| <= 4", "[batch]") {
  pgbench::Rng rng(7);
  for (const auto& [range, bound] : {std::pair{0.7, 1.0}, std::pair{4.0, 2.0}}) {
    INFO("|x| <= " << range);
    double worst_s = 0.0, worst_c = 0.0;
    for (int i = 0; i < 200000; ++i) {
      const double x = rng.uniform(-range, range);
      double s = 0.0, c = 0.0;
      pgbench::sincos_poly(x, s, c);
      worst_s = std::max(worst_s, ulps(std::sin(x), s));
      worst_c = std::max(worst_c, ulps(std::cos(x), c));
    }
    CHECK(worst_s <= bound);
    CHECK(worst_c <= bound);
  }
  // exact values and signs at the special points
  double s = 1.0, c = 0.0;
  pgbench::sincos_poly(0.0, s, c);
  CHECK(s == 0.0);
  CHECK_FALSE(std::signbit(s));
  CHECK(c == 1.0);
  pgbench::sincos_poly(-0.0, s, c);
  CHECK(s == 0.0);
  CHECK(std::signbit(s));
  // large arguments up to kSinCosMax: within 2 ulp
  for (double x : {1e3, -12345.678, 4e5, -pgbench::kSinCosMax}) {
    pgbench::sincos_poly(x, s, c);
    CHECK(ulps(std::sin(x), s) <= 2.0);
    CHECK(ulps(std::cos(x), c) <= 2.0);
  }
}

TEST_CASE("batch: sincos_small is bit for bit sincos_poly on |x| <= kSinCosSmall", "[batch]") {
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  const auto same = [&](double x) {
    double s0 = 0.0, c0 = 0.0, s1 = 0.0, c1 = 0.0;
    pgbench::sincos_poly(x, s0, c0);
    pgbench::sincos_small(x, s1, c1);
    return bits(s0) == bits(s1) && bits(c0) == bits(c1);
  };
  pgbench::Rng rng(8);
  int differ = 0;
  for (int i = 0; i < 200000; ++i) differ += same(rng.uniform(-pgbench::kSinCosSmall, pgbench::kSinCosSmall)) ? 0 : 1;
  // tiny magnitudes and the edges of the range
  for (double x : {0.0, -0.0, 1e-310, -1e-300, 1e-8, pgbench::kSinCosSmall, -pgbench::kSinCosSmall,
                   std::nextafter(pgbench::kSinCosSmall, 0.0)})
    differ += same(x) ? 0 : 1;
  CHECK(differ == 0);
  // just past pi/4 the reduction is no longer the identity: the range must stay below it
  CHECK(pgbench::kSinCosSmall < std::atan(1.0));
}

TEST_CASE("batch: one kernel interval agrees with cart_pole_interval to a few ulp", "[batch]") {
  CartPoleConfig p;
  p.rk4_substeps = GENERATE(1, 3);
  pgbench::Rng rng(11);
  const std::size_t n = 203;  // several chunks and a ragged end
  std::vector<State> xs(n);
  std::vector<double> f(n);
  for (std::size_t i = 0; i < n; ++i) {
    xs[i] = {rng.uniform(-0.7, 0.7), rng.uniform(-5.0, 5.0), rng.uniform(-2.4, 2.4), rng.uniform(-5.0, 5.0)};
    f[i] = rng.uniform(-10.0, 10.0);
  }
  const std::vector<State> ys = kernel_step(p, xs, f);
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    worst = std::max(worst, max_rel_diff(pgbench::cart_pole_interval(p, xs[i], f[i]), ys[i]));
  CHECK(worst <= 1e-14);
}

TEST_CASE("batch: a lane's result depends on nothing but its own inputs", "[batch]") {
  const CartPoleConfig p;
  pgbench::Rng rng(3);
  std::vector<State> xs(37);
  std::vector<double> f(37);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    xs[i] = {rng.uniform(-0.7, 0.7), rng.uniform(-3.0, 3.0), rng.uniform(-2.0, 2.0), rng.uniform(-3.0, 3.0)};
    f[i] = rng.uniform(-10.0, 10.0);
  }
  // lane 13 out of the polynomial's range (the scalar fallback runs for it) and lane 20 not finite
  xs[13][0] = 1e6;
  xs[20][0] = std::numeric_limits<double>::quiet_NaN();
  const std::vector<State> batch = kernel_step(p, xs, f);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    INFO("lane " << i);
    const std::vector<State> alone = kernel_step(p, {xs[i]}, {f[i]});
    if (i == 20) {
      CHECK(std::isnan(batch[i][0]));
      CHECK(std::isnan(alone[0][0]));
    } else {
      CHECK(batch[i] == alone[0]);  // bit for bit, wherever the lane sits
    }
  }
  // every stage angle of lane 13 is out of range, so the fallback takes std::sin/std::cos of each,
  // as the reference does; the kernel's arithmetic (fused multiply-adds) is not the reference's
  CHECK(max_rel_diff(pgbench::cart_pole_interval(p, xs[13], f[13]), batch[13]) <= 1e-15);
}

TEST_CASE("batch: batched and scalar rollouts agree on trajectories and exactly on test costs", "[batch]") {
  // 40 repeats' initial controllers on their fixed test sets (2,000 episodes of 500 steps), the
  // paper's default box and the uniform [-50, 50] box without clipping (mostly failing fast)
  Config cfg;
  const bool uniform = GENERATE(false, true);
  if (uniform) {
    cfg.init.kind = "uniform";
    cfg.plant_params<pgbench::CartPoleConfig>().clip_force = false;
  }
  const CartPole batched(cfg.plant_params<pgbench::CartPoleConfig>()),
      scalar(scalar_config(cfg.plant_params<pgbench::CartPoleConfig>()));
  const pgbench::ParamLayout layout = pgbench::param_layout(cfg, batched);
  double worst = 0.0;
  int episodes = 0;
  for (std::uint64_t rep = 0; rep < 40; ++rep) {
    pgbench::Rng init(pgbench::derive_seed(1, {rep, pgbench::kStreamInit}));
    const pgbench::Vec gains = pgbench::draw_initial_gains(cfg, batched, layout, init);
    REQUIRE(gains.size() == 4);
    const pgbench::TestSet test = pgbench::make_test_set(cfg.protocol, batched, rep);
    std::vector<EpisodeSpec> specs(test.starts.size());
    for (std::size_t i = 0; i < specs.size(); ++i) {
      specs[i].gains = gains;
      specs[i].start = test.starts[i];
    }
    std::vector<Trajectory> a, b;
    rollout(batched, specs, 500, true, a);
    rollout(scalar, specs, 500, true, b);
    for (std::size_t i = 0; i < specs.size(); ++i) {
      INFO("repeat " << rep << ", episode " << i);
      REQUIRE(a[i].length == b[i].length);
      CHECK(a[i].ret == b[i].ret);
      // every component of every recorded state (flat: (length + 1) x 4)
      REQUIRE(a[i].states.size() == b[i].states.size());
      REQUIRE(a[i].states.size() == 4 * static_cast<std::size_t>(a[i].length + 1));
      for (std::size_t t = 0; t < a[i].states.size(); ++t)
        worst = std::max(worst, std::abs(a[i].states[t] - b[i].states[t]));
      ++episodes;
    }
    // the evaluation's fast path gives the same mean
    CHECK(evaluate_controller(batched, gains, test.starts, {}, 500).mean_cost ==
          evaluate_controller(scalar, gains, test.starts, {}, 500).mean_cost);
  }
  CHECK(episodes == 2000);
  CHECK(worst <= 1e-11);
}

TEST_CASE("batch: the noisy plant draws the same noise on either kernel", "[batch]") {
  Config cfg;
  cfg.plant_params<pgbench::CartPoleConfig>().noise_level = 0.05;
  const CartPole batched(cfg.plant_params<pgbench::CartPoleConfig>()),
      scalar(scalar_config(cfg.plant_params<pgbench::CartPoleConfig>()));
  const pgbench::TestSet test = pgbench::make_test_set(cfg.protocol, batched, 0);
  std::vector<EpisodeSpec> specs(test.starts.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    specs[i].gains = Vec4(30.61, 7.77, 0.45, 1.72);
    specs[i].sigma = 1.0;
    specs[i].start = test.starts[i];
    specs[i].policy_seed = i;
    specs[i].plant_seed = 1000 + i;
  }
  std::vector<Trajectory> a, b;
  rollout(batched, specs, 200, true, a);
  rollout(scalar, specs, 200, true, b);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    INFO("episode " << i);
    REQUIRE(a[i].length == b[i].length);
    CHECK(a[i].ret == b[i].ret);
    const auto last = static_cast<std::size_t>(a[i].length);
    CHECK(max_rel_diff(at(a[i].state(last)), at(b[i].state(last))) <= 1e-11);
  }
}
