// SNES (methods/snes.hpp) against what it did not produce: the paper's utilities and one
// generation's update computed by hand, convergence on the sphere and on an ill-conditioned
// separable ellipsoid, and the method learning the Dean et al. LQR to near its exact optimum.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "config/load.hpp"
#include "core/rng.hpp"
#include "experiment/optimum.hpp"
#include "experiment/train.hpp"
#include "methods/snes.hpp"
#include "registry/registry.hpp"
#include "registry/run_config.hpp"

using namespace pgbench;

namespace {
Vec Vec2(double a, double b) {
  Vec v(2);
  v << a, b;
  return v;
}
// generations of the bare strategy from mu0 = (1, ..., 1) until f(mean) > -1e-10; the
// evaluations it took (lambda per generation), or -1 after `max_evaluations`
template <class F>
long evaluations_to_solve(F f, std::size_t d, long max_evaluations, std::uint64_t seed) {
  SnesConfig c;
  c.sigma0 = 1.0;
  Snes es(c, d);
  es.reset(Vec::Ones(static_cast<Eigen::Index>(d)));
  Rng rng(seed);
  std::vector<double> returns(es.population());
  for (long used = 0; used < max_evaluations; used += static_cast<long>(es.population())) {
    if (f(es.mean()) > -1e-10) return used;
    es.sample(rng);
    for (std::size_t k = 0; k < es.population(); ++k) returns[k] = f(es.candidate(k));
    REQUIRE(es.tell(returns));
  }
  return -1;
}
double sphere(const Vec& x) { return -x.squaredNorm(); }
// condition number 1e6: f = -sum_i 10^(6 (i - 1)/(d - 1)) x_i^2
double ellipsoid(const Vec& x) {
  double s = 0.0;
  const auto d = static_cast<double>(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i)
    s += std::pow(10.0, 6.0 * static_cast<double>(i) / (d - 1.0)) * x[i] * x[i];
  return -s;
}
}  // namespace

TEST_CASE("snes: the paper's defaults and utilities", "[snes]") {
  const SnesConfig c;
  // lambda = 4 + floor(3 ln d): 4 for d = 1, 8 for the cart-pole's 4 gains, 10 for 9, 9 for 6
  CHECK(snes_paper_population(1) == 4);
  CHECK(snes_paper_population(4) == 8);
  CHECK(snes_paper_population(9) == 10);
  CHECK(snes_paper_population(6) == 9);
  CHECK(Snes(c, 4).population() == 8);
  // the method raises it to divide eval_every, so that every test falls between generations
  Config core;
  CHECK(snes_population(core, c, 4) == 10);  // 8 raised to a divisor of 50
  CHECK(snes_population(core, c, 6) == 10);
  core.protocol.eval_every = 200;
  CHECK(snes_population(core, c, 9) == 10);
  core.protocol.eval_every = 48;
  CHECK(snes_population(core, c, 4) == 8);
  SnesConfig m;
  m.mirrored = true;
  core.protocol.eval_every = 45;  // only odd divisors: mirrored pairs cannot fit, refused
  ParamLayout six;
  six.state_dim = 6;
  six.action_dim = 1;
  CHECK_THROWS_WITH(validate_snes(core, m, six),
                    Catch::Contains("/estimator/snes/population") && Catch::Contains("even"));
  SnesConfig one;
  one.population = 1;
  CHECK_THROWS_WITH(validate_snes(core, one, six), Catch::Contains("at least 2"));
  // eta_sigma = (3 + ln d)/(5 sqrt d)
  CHECK(Snes(c, 4).eta_sigma() == Approx((3.0 + std::log(4.0)) / 10.0));
  // lambda = 4: max(0, ln 3 - ln k) = ln 3, ln 3/2, 0, 0 over their sum ln 4.5, minus 1/4
  const Snes one_gain(c, 1);
  const auto& u = one_gain.utilities();
  REQUIRE(u.size() == 4);
  CHECK(u[0] == Approx(std::log(3.0) / std::log(4.5) - 0.25).epsilon(1e-14));
  CHECK(u[1] == Approx(std::log(1.5) / std::log(4.5) - 0.25).epsilon(1e-14));
  CHECK(u[2] == -0.25);
  CHECK(u[3] == -0.25);
  double sum = 0.0;
  const Snes many(c, 50);
  for (double x : many.utilities()) sum += x;
  CHECK(sum == Approx(0.0).margin(1e-15));
}

TEST_CASE("snes: one generation's update against a hand computation", "[snes]") {
  // d = 2, lambda = 4, mu = (0.5, -1), sigma = (2, 2); the returns rank the samples 3, 1, 4, 2
  SnesConfig c;
  c.population = 4;
  c.sigma0 = 2.0;
  Snes es(c, 2);
  es.reset(Vec2(0.5, -1.0));
  const std::vector<Vec> s{Vec2(1.0, 0.5), Vec2(-1.0, 2.0), Vec2(2.0, -1.0), Vec2(0.0, 0.0)};
  const std::vector<double> returns{-1.0, -3.0, 5.0, -2.0};
  REQUIRE(es.tell(s, returns));
  // u = (0.480423, 0.019577, -0.25, -0.25) by rank; grad_mu = 0.480423 (2, -1) + 0.019577 (1, 0.5)
  // - 0.25 (0, 0) - 0.25 (-1, 2) = (1.230423, -0.970634); grad_sigma = 0.480423 (3, 0) + 0.019577
  // (0, -0.75) - 0.25 (-1, -1) - 0.25 (0, 3) = (1.691268, -0.514683); eta_sigma = (3 + ln 2)/(5
  // sqrt 2) = 0.522290
  CHECK(es.mean()[0] == Approx(2.9608454206183703).epsilon(1e-13));   // 0.5 + 2 x 1.230423
  CHECK(es.mean()[1] == Approx(-2.9412681309275555).epsilon(1e-13));  // -1 + 2 x -0.970634
  CHECK(es.sigma()[0] == Approx(3.110592733936864).epsilon(1e-13));   // 2 exp(0.261145 x 1.691268)
  CHECK(es.sigma()[1] == Approx(1.7484686140864096).epsilon(1e-13));  // 2 exp(0.261145 x -0.514683)
  // equal returns keep sample order: the update is the same for any such order of equal ones
  Snes tie(c, 2);
  tie.reset(Vec2(0.0, 0.0));
  REQUIRE(tie.tell(s, std::vector<double>{1.0, 1.0, 1.0, 1.0}));
  // ranks 1..4 in sample order: grad_mu = 0.480423 (1, 0.5) + 0.019577 (-1, 2) - 0.25 (2, -1)
  CHECK(tie.mean()[0] == Approx(2.0 * (0.48042271030918515 - 0.01957728969081496 - 0.5)).epsilon(1e-13));
  // mirrored sampling: s_1 = -s_0
  SnesConfig mc = c;
  mc.mirrored = true;
  Snes mirrored(mc, 3);
  mirrored.reset(Vec::Zero(3));
  Rng rng(7);
  const auto& drawn = mirrored.sample(rng);
  CHECK(drawn[1] == -drawn[0]);
  CHECK(drawn[3] == -drawn[2]);
}

TEST_CASE("snes: solves the sphere and an ill-conditioned separable ellipsoid", "[snes]") {
  // d = 10, lambda = 10: from (1, ..., 1) to f(mean) > -1e-10. SNES adapts one sigma per
  // coordinate, so the ellipsoid (condition 1e6) costs only the adaptation more than the sphere
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    const long s = evaluations_to_solve(sphere, 10, 100000, seed);
    const long e = evaluations_to_solve(ellipsoid, 10, 100000, seed);
    INFO("sphere " << s << " evaluations, ellipsoid " << e);
    CHECK(s > 0);
    CHECK(s <= 3000);  // measured 2,160-2,310
    CHECK(e > 0);
    CHECK(e <= 4500);  // measured 3,020-3,160
  }
}

TEST_CASE("snes: learns the Dean et al. LQR to within 10% of its exact optimum", "[snes][slow]") {
  Config cfg = load_config(std::string(PGBENCH_SOURCE_DIR) + "/presets/lqr/snes.json", {"protocol.repeats=10"});
  resolve(cfg);
  validate(cfg);
  const TrainOutput out = train(cfg, 2);
  const auto plant = make_plant(cfg);
  const double optimum = exact_optimum(*plant, cfg.protocol.test_steps)->cost;
  std::vector<double> gaps;
  const ParamLayout layout = param_layout(cfg, *plant);
  for (const auto& r : out.runs) {
    CHECK_FALSE(r.diverged);
    const Vec gains = layout.gains_of(r.final_params);
    gaps.push_back((optimum - *plant->exact_return(gains.data(), cfg.protocol.test_steps)) / std::abs(optimum));
  }
  std::sort(gaps.begin(), gaps.end());
  const double median = 0.5 * (gaps[4] + gaps[5]);
  INFO("median gap " << median);
  CHECK(median < 0.10);
}
