// The double pole as a plant (plant/double_pole.hpp): its interval is two RK4 steps of Wieland's
// equations, its reward is the paper's form over three components, its starts follow the
// benchmark, and its initial-controller box is stabilising around the reference LQR gain.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/rng.hpp"
#include "experiment/evaluate.hpp"
#include "experiment/learn.hpp"
#include "experiment/setup.hpp"
#include "plant/double_pole.hpp"
#include "registry/registry.hpp"
#include "registry/run_config.hpp"

using namespace pgbench;

namespace {
Config double_pole_config() {
  Config cfg = load_config("", {"plant.name=doublepole"});
  resolve(cfg);
  return cfg;
}
}  // namespace

TEST_CASE("double_pole: one control interval is two RK4 steps of 0.01 s of Wieland's equations", "[double_pole]") {
  const Config cfg = double_pole_config();
  const auto plant = make_plant(cfg);
  REQUIRE(plant->spec().state_dim() == 6);
  REQUIRE(plant->spec().action_dim() == 1);
  const double x[6] = {0.1, -0.2, 0.05, 0.3, -0.02, 0.1}, f = 3.0;
  double next[6], mid[6], want[6];
  plant->interval(x, &f, next);
  DoublePoleParams p;  // the defaults are the benchmark's, as the plant's
  double_pole_rk4(p, x, f, 0.01, mid);
  double_pole_rk4(p, mid, f, 0.01, want);
  for (int k = 0; k < 6; ++k) CHECK(next[k] == want[k]);
}

TEST_CASE("double_pole: the reward judges the cart and both poles", "[double_pole]") {
  const auto* dp = dynamic_cast<const DoublePole*>(make_plant(double_pole_config()).release());
  REQUIRE(dp);
  const double target[6] = {0.04, 1.0, 0.04, 1.0, -0.04, 1.0}, other[6] = {0.06, 0, 0, 0, 0, 0},
               pole2[6] = {0, 0, 0, 0, 0.63, 0}, cart[6] = {-2.41, 0, 0, 0, 0, 0};
  CHECK(dp->judge(target) == Region::kTarget);
  CHECK(dp->judge(other) == Region::kOther);
  CHECK(dp->judge(pole2) == Region::kFailed);  // 36 degrees = 0.6283 rad
  CHECK(dp->judge(cart) == Region::kFailed);
  delete dp;
}

TEST_CASE("double_pole: starts tilt pole 1 and place the cart, everything else at rest", "[double_pole]") {
  const auto plant = make_plant(double_pole_config());
  Rng rng(3);
  double lo1 = 1, hi1 = -1, lox = 1, hix = -1;
  for (int i = 0; i < 2000; ++i) {
    double x[6];
    plant->draw_start(rng, x);
    CHECK(x[1] == 0.0);
    CHECK(x[3] == 0.0);
    CHECK(x[4] == 0.0);
    CHECK(x[5] == 0.0);
    lo1 = std::min(lo1, x[2]);
    hi1 = std::max(hi1, x[2]);
    lox = std::min(lox, x[0]);
    hix = std::max(hix, x[0]);
  }
  CHECK(lo1 >= -0.07);
  CHECK(hi1 <= 0.07);
  CHECK(lo1 < -0.069);
  CHECK(hi1 > 0.069);
  CHECK(lox < -0.49);
  CHECK(hix > 0.49);
}

TEST_CASE("double_pole: the reference LQR gain balances both poles, and the initial box is stabilising",
          "[double_pole]") {
  Config cfg = double_pole_config();
  validate(cfg);
  const auto plant = make_plant(cfg);
  const ParamLayout layout = param_layout(cfg, *plant);
  Vec ref(6);
  for (Eigen::Index j = 0; j < 6; ++j) ref[j] = cfg.init.gains[static_cast<std::size_t>(j)];
  // the linearisation leaves the Coulomb friction out, so the continuous-time Jacobian's
  // discretisation decides: the reference gain is stabilising, and so is every draw of the box
  CHECK(is_stabilising(*plant, ref));
  const TestSet test = make_test_set(cfg.protocol, *plant, 0);
  const EvalResult r = evaluate_controller(*plant, ref, test.starts, test.noise_seeds, cfg.protocol.test_steps);
  CHECK(r.failures == 0);
  CHECK(r.mean_cost > -250.0);
  Rng rng(5);
  for (int i = 0; i < 50; ++i) CHECK(is_stabilising(*plant, draw_initial_gains(cfg, *plant, layout, rng)));
}
