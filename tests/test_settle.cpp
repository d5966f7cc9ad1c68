// Tests of plant/settle (certified settled sets), core/enclosure (the interval jets they rest
// on), the cart-pole's certificate (plant/cart_pole_settle.cpp) and the rollout engine's early
// exit: checked against hand computations, against sampled points, and against full simulation.
#include <algorithm>
#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "config/load.hpp"
#include "core/enclosure.hpp"
#include "core/rng.hpp"
#include "plant/cart_pole.hpp"
#include "plant/settle.hpp"
#include "registry/run_config.hpp"
#include "rollout/rollout.hpp"

using pgbench::CartPole;
using pgbench::CartPoleConfig;
using pgbench::Enclosure;
using pgbench::EpisodeSpec;
using pgbench::Jet;
using pgbench::Rng;
using pgbench::SettledSet;
using pgbench::Trajectory;

namespace {

bool inside(const Enclosure& e, long double x) { return e.lo <= x && x <= e.hi; }

// controllers that stabilise the cart-pole: the default fixed start, a learned one (the
// performance docs' evaluate example), a slow one and a fast stiff one
const std::vector<std::array<double, 4>> kGood{
    {30.61, 7.77, 0.45, 1.72}, {66.38, 17.2, 10.0, 11.11}, {20.0, 3.0, 0.3, 1.0}, {150.0, 30.0, 20.0, 25.0}};

// The exact bits of two trajectories' results.
bool same_result(const Trajectory& a, const Trajectory& b) {
  return a.length == b.length && a.failed == b.failed &&
         std::bit_cast<std::uint64_t>(a.ret) == std::bit_cast<std::uint64_t>(b.ret);
}

// x with U x = y (U upper triangular, row-major, dim 4)
std::array<double, 4> solve_upper(const SettledSet& s, const std::array<double, 4>& y) {
  std::array<double, 4> x{};
  for (int r = 3; r >= 0; --r) {
    double acc = y[static_cast<std::size_t>(r)];
    for (std::size_t j = static_cast<std::size_t>(r) + 1; j < 4; ++j)
      acc -= s.u[static_cast<std::size_t>(r) * 4 + j] * x[j];
    x[static_cast<std::size_t>(r)] = acc / s.u[static_cast<std::size_t>(r) * 5];
  }
  return x;
}

// A state of S: uniform in the ellipsoid, or on its boundary; pulled in until contains() holds.
std::array<double, 4> sample_in(const SettledSet& s, Rng& rng, bool boundary) {
  std::array<double, 4> y{};
  double norm = 0.0;
  for (double& v : y) {
    v = rng.normal();
    norm += v * v;
  }
  const double radius = std::sqrt(s.level) * (boundary ? 1.0 : std::pow(rng.uniform(), 0.25)) / std::sqrt(norm);
  for (double& v : y) v *= radius;
  std::array<double, 4> x = solve_upper(s, y);
  while (!s.contains(x.data()))
    for (double& v : x) v *= 1.0 - 1e-12;
  return x;
}

}  // namespace

TEST_CASE("settle: enclosures hold the exact results of sampled points", "[settle]") {
  Rng rng(11);
  for (int it = 0; it < 20000; ++it) {
    const double a0 = rng.uniform(-1.4, 1.4), a1 = a0 + rng.uniform(0.0, 0.1);
    const double b0 = rng.uniform(-3.0, 3.0), b1 = b0 + rng.uniform(0.0, 0.5);
    const Enclosure a(a0, a1), b(b0, b1);
    const long double x = a0 + (a1 - a0) * static_cast<long double>(rng.uniform());
    const long double y = b0 + (b1 - b0) * static_cast<long double>(rng.uniform());
    CHECK(inside(a + b, x + y));
    CHECK(inside(a - b, x - y));
    CHECK(inside(a * b, x * y));
    if (b0 > 0.0 || b1 < 0.0) CHECK(inside(a / b, x / y));
    CHECK(inside(sqr(b), y * y));
    CHECK(inside(sin(a), std::sin(x)));
    CHECK(inside(cos(a), std::cos(x)));
  }
  // a divisor holding 0 gives the whole line; so does a NaN
  CHECK(std::isinf((Enclosure(1.0) / Enclosure(-1.0, 1.0)).hi));
  CHECK_FALSE((Enclosure(1.0) * Enclosure(std::nan(""))).finite());
}

TEST_CASE("settle: jets enclose the derivative over the whole box", "[settle]") {
  // f(x, y) = sin(x) y / (2 + cos(x y)), its gradient by hand at sampled points of the box
  using J2 = Jet<2>;
  const Enclosure bx(-0.3, 0.2), by(0.5, 0.9);
  const J2 x = J2::input(bx, 0), y = J2::input(by, 1);
  const J2 f = sin(x) * y / (J2(2.0) + cos(x * y));
  Rng rng(5);
  for (int it = 0; it < 10000; ++it) {
    const long double px = bx.lo + (bx.hi - bx.lo) * static_cast<long double>(rng.uniform());
    const long double py = by.lo + (by.hi - by.lo) * static_cast<long double>(rng.uniform());
    const long double d = 2.0L + std::cos(px * py);
    const long double fx = (std::cos(px) * py * d + std::sin(px) * py * py * std::sin(px * py)) / (d * d);
    const long double fy = (std::sin(px) * d + std::sin(px) * py * px * std::sin(px * py)) / (d * d);
    CHECK(inside(f.v, std::sin(px) * py / d));
    CHECK(inside(f.d[0], fx));
    CHECK(inside(f.d[1], fy));
  }
}

TEST_CASE("settle: a linear map's certificate is the hand-computed Lyapunov ellipsoid", "[settle]") {
  // f(x) = M x, M = diag(0.5, -0.5): rho(M) = 0.5, so r = 0.75 and A = M / r = diag(2/3, -2/3);
  // P = (9/5) I solves A'PA - P = -I (P (4/9 - 1) = -I), so U = sqrt(9/5) I, the box per unit
  // radius is sqrt(5/9), and |x_0| <= 0.1 allows c = 0.1 / sqrt(5/9), c^2 = 0.018; kappa = 0.5
  pgbench::SettleProblem pr;
  pr.dim = 2;
  pr.bounds = {{0, 0.1}};
  double factor = 0.5;
  pr.enclose = [&factor](const std::vector<double>&, std::vector<Enclosure>& j) {
    j = {Enclosure(factor), Enclosure(0.0), Enclosure(0.0), Enclosure(-factor)};
    return true;
  };
  const auto s = pgbench::certify_settled(pr);
  REQUIRE(s.has_value());
  CHECK(s->u[0] == Approx(std::sqrt(9.0 / 5.0)).epsilon(1e-12));
  CHECK(s->u[1] == 0.0);
  CHECK(s->u[2] == 0.0);
  CHECK(s->u[3] == Approx(std::sqrt(9.0 / 5.0)).epsilon(1e-12));
  CHECK(s->level == Approx(0.018).epsilon(1e-8));
  CHECK(s->level < 0.018);
  CHECK(s->kappa == Approx(0.5).epsilon(1e-9));
  // an unstable map has none, nor has one whose contraction is within the margin of 1
  factor = 1.1;
  CHECK_FALSE(pgbench::certify_settled(pr).has_value());
  factor = 1.0 - 1e-8;
  CHECK_FALSE(pgbench::certify_settled(pr).has_value());
  // nor has a map whose enclosure fails on every box
  pr.enclose = [](const std::vector<double>&, std::vector<Enclosure>&) { return false; };
  CHECK_FALSE(pgbench::certify_settled(pr).has_value());
}

TEST_CASE("settle: the cart-pole's sets lie inside the target region, for stabilising gains only", "[settle]") {
  const CartPoleConfig p;
  for (const auto& g : kGood) {
    INFO(g[0] << "," << g[1] << "," << g[2] << "," << g[3]);
    const auto s = pgbench::cart_pole_settled_set(p, g.data());
    REQUIRE(s.has_value());
    CHECK(s->kappa <= 1.0 - pgbench::kSettleMargin);
    // the largest |angle| and |position| over S: sqrt(level) |U^-1 row i| (sampled on the boundary)
    Rng rng(3);
    double angle = 0.0, position = 0.0, force = 0.0;
    for (int i = 0; i < 20000; ++i) {
      const auto x = sample_in(*s, rng, true);
      angle = std::max(angle, std::abs(x[0]));
      position = std::max(position, std::abs(x[2]));
      force = std::max(force, std::abs(g[0] * x[0] + g[1] * x[1] + g[2] * x[2] + g[3] * x[3]));
    }
    CHECK(angle <= p.target_angle);
    CHECK(position <= p.target_position);
    CHECK(force < p.force_limit);
  }
  // no set for a controller that does not stabilise, nor when the exit is off or the kernel scalar
  const std::array<double, 4> none{0.0, 0.0, 0.0, 0.0}, wrong{-30.0, -7.0, -0.4, -1.7};
  CHECK_FALSE(pgbench::cart_pole_settled_set(p, none.data()).has_value());
  CHECK_FALSE(pgbench::cart_pole_settled_set(p, wrong.data()).has_value());
  CartPoleConfig off;
  off.early_exit = false;
  CHECK_FALSE(CartPole(off).settled_set(kGood[0].data()).has_value());
  CartPoleConfig scalar;
  scalar.kernel = "scalar";
  CHECK_FALSE(CartPole(scalar).settled_set(kGood[0].data()).has_value());
  CHECK(CartPole(p).settled_set(kGood[0].data()).has_value());
}

TEST_CASE("settle: 10^6 states of certified sets stay in the target region to the horizon", "[settle][slow]") {
  // every sampled state, half of them on the set's boundary, simulated for a whole test episode
  // by the batched kernel with the exit off: every step earns 0. One step of each also stays in
  // the set itself (what the certificate proves), and 10^4 of each controller's states stay in
  // the target under the scalar reference too.
  CartPoleConfig p;
  p.early_exit = false;
  const CartPole plant(p);
  constexpr int kSteps = 500;
  constexpr std::size_t kPerController = 250000;
  std::size_t states = 0;
  for (const auto& g : kGood) {
    INFO(g[0] << "," << g[1] << "," << g[2] << "," << g[3]);
    const auto s = pgbench::cart_pole_settled_set(CartPoleConfig{}, g.data());
    REQUIRE(s.has_value());
    Rng rng(std::bit_cast<std::uint64_t>(g[0]));
    std::vector<EpisodeSpec> specs(kPerController);
    for (std::size_t i = 0; i < kPerController; ++i) {
      const auto x = sample_in(*s, rng, i % 2 == 0);
      specs[i].gains = Eigen::Vector4d(g[0], g[1], g[2], g[3]);
      specs[i].start.assign(x.begin(), x.end());
    }
    std::vector<Trajectory> out;
    rollout(plant, specs, kSteps, false, out);
    std::size_t bad = 0;
    for (const Trajectory& t : out) bad += (t.failed || t.length != kSteps || t.ret != 0.0) ? 1 : 0;
    CHECK(bad == 0);
    std::vector<Trajectory> one;
    rollout(plant, specs, 1, true, one);
    std::size_t left = 0;
    for (const Trajectory& t : one) left += s->contains(t.state(1)) ? 0U : 1U;
    CHECK(left == 0);
    std::size_t scalar_bad = 0;
    for (std::size_t i = 0; i < 10000; ++i) {
      pgbench::CartPoleState x{specs[i].start[0], specs[i].start[1], specs[i].start[2], specs[i].start[3]};
      for (int t = 0; t < kSteps; ++t) {
        double f = g[0] * x[0];
        for (std::size_t j = 1; j < 4; ++j) f = f + g[j] * x[j];
        x = pgbench::cart_pole_interval(p, x, plant.applied_force(f));
        scalar_bad += plant.judge(x) == pgbench::Region::kTarget ? 0U : 1U;
      }
    }
    CHECK(scalar_bad == 0);
    states += kPerController;
  }
  CHECK(states == 1000000);
}

TEST_CASE("settle: the early exit changes no length, failure or return", "[settle][rollout]") {
  // controllers good, poor, clipping and unstable, each over starts of the test distribution, in
  // one batch with explored and affine episodes between them (which never exit): every result the
  // same bits with the exit on and off, and the exit skipped steps
  CartPoleConfig off_cfg;
  off_cfg.early_exit = false;
  const CartPole on{CartPoleConfig{}}, off{off_cfg};
  Rng rng(42);
  std::vector<EpisodeSpec> specs;
  std::vector<std::array<double, 4>> gains = kGood;
  for (int i = 0; i < 12; ++i)
    gains.push_back({rng.uniform(0.0, 80.0), rng.uniform(0.0, 20.0), rng.uniform(0.0, 12.0), rng.uniform(0.0, 15.0)});
  gains.push_back({300.0, 60.0, 40.0, 50.0});  // clips often
  for (const auto& g : gains) {
    for (int e = 0; e < 60; ++e) {
      EpisodeSpec s;
      s.gains = Eigen::Vector4d(g[0], g[1], g[2], g[3]);
      s.start = {rng.uniform(-0.2, 0.2), 0.0, rng.uniform(-0.5, 0.5), 0.0};
      if (e == 7) {
        s.sigma = 0.5;
        s.policy_seed = 9;
      }
      if (e == 8) s.offset = Eigen::VectorXd::Constant(1, 0.25);
      specs.push_back(s);
    }
  }
  for (const int steps : {500, 5000}) {
    std::vector<Trajectory> a, b;
    const std::uint64_t skipped0 = pgbench::plant_steps_skipped();
    rollout(on, specs, steps, false, a);
    const std::uint64_t skipped = pgbench::plant_steps_skipped() - skipped0;
    rollout(off, specs, steps, false, b);
    REQUIRE(a.size() == b.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) differ += same_result(a[i], b[i]) ? 0U : 1U;
    CHECK(differ == 0);
    CHECK(skipped > static_cast<std::uint64_t>(steps) * specs.size() / 10);
  }
  // a recording rollout and a noisy plant never exit
  std::vector<Trajectory> rec;
  const std::uint64_t skipped0 = pgbench::plant_steps_skipped();
  rollout(on, std::span<const EpisodeSpec>(specs).first(60), 500, true, rec);
  CartPoleConfig noisy;
  noisy.noise_level = 0.01;
  rollout(CartPole(noisy), std::span<const EpisodeSpec>(specs).first(60), 500, false, rec);
  CHECK(pgbench::plant_steps_skipped() == skipped0);
}

TEST_CASE("settle: plant.early_exit is read but never echoed", "[settle][config]") {
  pgbench::Config cfg;
  cfg.plant_params<CartPoleConfig>().early_exit = false;
  CHECK_FALSE(pgbench::echo_json(cfg)["plant"].contains("early_exit"));
  CHECK(pgbench::to_json(cfg)["plant"]["early_exit"] == false);
}
