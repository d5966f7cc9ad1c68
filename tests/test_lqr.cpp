// The LQR plant (plant/lqr.hpp): its Monte-Carlo test cost against the exact J(K), its
// configuration checks, its noise-free interval, and `optimum` on it and on the cart-pole.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "core/json.hpp"
#include "core/rng.hpp"
#include "experiment/evaluate.hpp"
#include "experiment/learn.hpp"
#include "experiment/optimum.hpp"
#include "experiment/setup.hpp"
#include "experiment/train.hpp"
#include "io/context.hpp"
#include "io/results.hpp"
#include "plant/lqr.hpp"
#include "registry/registry.hpp"
#include "registry/run_config.hpp"
#include "rollout/episode_source.hpp"
#include "stats/stats.hpp"
#include "sweep/sweep.hpp"

using namespace pgbench;

namespace {

Config lqr_config(const std::vector<std::string>& sets = {}) {
  std::vector<std::string> all{"plant.name=lqr"};
  all.insert(all.end(), sets.begin(), sets.end());
  Config cfg = load_config("", all);
  resolve(cfg);
  return cfg;
}

const std::vector<std::string> kDoubleIntegrator{"plant.states=2",          "plant.inputs=1",    "plant.A=[1,1,0,1]",
                                                 "plant.B=[0,1]",           "plant.Q=[1,0,0,1]", "plant.R=[1]",
                                                 "plant.W=[1e-4,0,0,1e-4]", "plant.mu0=[-1,0]",  "plant.S0=[0,0,0,0]"};

// The mean test cost of `episodes` episodes of u = K x, with its standard error.
std::pair<double, double> monte_carlo(const Plant& plant, const Vec& gains, int episodes, int steps,
                                      std::uint64_t seed) {
  Rng rng(seed);
  const auto starts = draw_starts(plant, episodes, rng);
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < episodes; ++i) seeds.push_back(derive_seed(seed, {static_cast<std::uint64_t>(i)}));
  const EvalResult r = evaluate_controller(plant, gains, starts, seeds, steps);
  return {r.mean_cost, stddev(r.costs) / std::sqrt(static_cast<double>(episodes))};
}

}  // namespace

TEST_CASE("lqr: the Monte-Carlo test cost of a fixed gain agrees with the exact J(K)", "[lqr]") {
  for (int instance = 0; instance < 2; ++instance) {
    Config cfg = instance == 0 ? lqr_config() : lqr_config(kDoubleIntegrator);
    validate(cfg, Use::kFixedController);
    const auto plant = make_plant(cfg);
    const int steps = instance == 0 ? 50 : 10;
    // a stabilising gain that is not the optimum: the DARE gain, scaled
    const auto opt = exact_optimum(*plant, steps);
    REQUIRE(opt);
    const Vec gains = 0.7 * opt->dare_gains;
    const double exact = *plant->exact_return(gains.data(), steps);
    const auto [mc, se] = monte_carlo(*plant, gains, 20000, steps, 11 + static_cast<std::uint64_t>(instance));
    INFO("instance " << instance << ": exact " << exact << ", Monte Carlo " << mc << " +- " << se);
    CHECK(std::abs(mc - exact) < 4.0 * se);
    CHECK(se > 0.0);
    // and the optimum is better than the scaled gain, the DARE gain no better than the optimum
    CHECK(opt->cost >= exact);
    CHECK(opt->cost >= opt->dare_cost);
    CHECK(opt->converged);
    CHECK(opt->dare_residual < 1e-10);
  }
}

TEST_CASE("lqr: the noise-free interval is A x + B u", "[lqr]") {
  const auto plant = make_plant(lqr_config());
  const double x[3] = {1.0, -2.0, 0.5}, u[3] = {0.1, 0.2, -0.3};
  double next[3];
  plant->interval(x, u, next);
  // A = [[1.01, 0.01, 0], [0.01, 1.01, 0.01], [0, 0.01, 1.01]], B = I
  CHECK(next[0] == Approx(1.01 * 1.0 + 0.01 * -2.0 + 0.1).epsilon(1e-15));
  CHECK(next[1] == Approx(0.01 * 1.0 + 1.01 * -2.0 + 0.01 * 0.5 + 0.2).epsilon(1e-15));
  CHECK(next[2] == Approx(0.01 * -2.0 + 1.01 * 0.5 - 0.3).epsilon(1e-15));
  CHECK(plant->spec().state_dim() == 3);
  CHECK(plant->spec().action_dim() == 3);
}

TEST_CASE("lqr: bad matrices are config errors naming the field", "[lqr]") {
  const auto rejects = [](const std::vector<std::string>& sets, const std::string& what) {
    INFO(what);
    Config cfg = lqr_config(sets);
    try {
      validate(cfg);
      FAIL("accepted");
    } catch (const ConfigError& e) {
      CHECK_THAT(e.what(), Catch::Contains(what));
    }
  };
  rejects({"plant.A=[1,2,3]"}, "/plant/A: expected 9 numbers (3 x 3, row-major), got 3");
  rejects({"plant.Q=[1,1,0,0,1,0,0,0,1]"}, "/plant/Q: not symmetric");
  rejects({"plant.R=[1,0,0,0,-1,0,0,0,1]"}, "/plant/R: not positive definite");
  rejects({"plant.W=[-1,0,0,0,1,0,0,0,1]"}, "/plant/W: not positive semidefinite");
  rejects({"plant.mu0=[0,0]"}, "/plant/mu0: expected 3 numbers");
  // the initial controller has one entry per gain of the plant: 9 here
  rejects({"init.kind=fixed", "init.gains=[1,2,3,4]"}, "/init/gains: expected 9 numbers");
  // and a chosen plant brings its own initial controller kind
  CHECK(lqr_config().init.kind == "zero");
  CHECK(Config().init.kind == "random_stabilising");
}

TEST_CASE("lqr: a diverging episode ends with the stated penalty", "[lqr]") {
  Config cfg = lqr_config({"plant.divergence_bound=10", "plant.divergence_penalty=1000", "plant.W=[0,0,0,0,0,0,0,0,0]",
                           "plant.S0=[0,0,0,0,0,0,0,0,0]", "plant.mu0=[1,1,1]"});
  validate(cfg, Use::kFixedController);
  const auto plant = make_plant(cfg);
  Vec gains = Vec::Zero(9);
  for (int i = 0; i < 3; ++i) gains[i * 3 + i] = 1.0;  // u = x: A + I doubles the state each step
  const EvalResult r = evaluate_controller(*plant, gains, {State{1.0, 1.0, 1.0}}, {}, 100);
  // the state passes 10 at step t = 3 (x_4 of about 16.4): four steps of cost, then the penalty
  CHECK(r.failed[0] == 1);
  CHECK(r.lengths[0] == 4);
  CHECK(r.costs[0] < -1000.0);
}

TEST_CASE("optimum: the offline search of the cart-pole's test cost improves on every start, deterministically",
          "[lqr][optimum]") {
  Config cfg;
  resolve(cfg);
  const SearchBudget budget{2, 400, 2.0};
  const SearchResult a = search_optimum(cfg, 0, budget), b = search_optimum(cfg, 0, budget);
  REQUIRE(a.runs.size() == 2);
  CHECK(a.cost == b.cost);
  CHECK(a.gains == b.gains);
  const auto plant = make_plant(cfg);
  const TestSet test = make_test_set(cfg.protocol, *plant, 0);
  for (const auto& run : a.runs) {
    const double start = evaluate_controller(*plant, run.start, test.starts, test.noise_seeds, 500).mean_cost;
    CHECK(run.cost > start + 50.0);  // from about -240 to better than -190 within 400 evaluations
    CHECK(run.evaluations <= 400);
    CHECK(evaluate_controller(*plant, run.gains, test.starts, test.noise_seeds, 500).mean_cost == run.cost);
  }
  CHECK(a.cost >= std::max(a.runs[0].cost, a.runs[1].cost));
}

TEST_CASE("lqr: a training result gives every run's exact cost and its gap to the exact optimum", "[lqr]") {
  Config cfg = load_config(std::string(PGBENCH_SOURCE_DIR) + "/presets/lqr/double-integrator.json",
                           {"protocol.episodes=2000", "protocol.repeats=3"});
  resolve(cfg);
  validate(cfg);
  const TrainOutput out = train(cfg, 2);
  const Json j = train_result_json(cfg, out, RunContext{});
  const auto plant = make_plant(cfg);
  const double optimum = exact_optimum(*plant, cfg.protocol.test_steps)->cost;
  CHECK(j.at("summary").at("optimum_cost").get<double>() == optimum);
  for (const auto& run : j.at("runs")) {
    const auto g = run.at("final").at("gains").get<std::vector<double>>();
    const double exact = *plant->exact_return(g.data(), cfg.protocol.test_steps);
    CHECK(run.at("final_exact_cost").get<double>() == exact);
    CHECK(run.at("optimality_gap").get<double>() == Approx((optimum - exact) / std::abs(optimum)));
    CHECK(run.at("optimality_gap").get<double>() >= 0.0);  // nothing beats the optimum
  }
  // a sweep writes the same bytes a run at a time
  std::string streamed;
  write_train_result(cfg, out, RunContext{}, [&](const std::string& piece) { streamed += piece; });
  CHECK(streamed == dump_json(j));
  // the cart-pole has no closed form: no such fields
  Config cp;
  cp.protocol.episodes = 100;
  cp.protocol.repeats = 1;
  resolve(cp);
  const Json c = train_result_json(cp, train(cp, 1), RunContext{});
  CHECK_FALSE(c.at("summary").contains("optimality_gap"));
  CHECK_FALSE(c.at("runs").at(0).contains("final_exact_cost"));
}

TEST_CASE("lqr: its levels are relative to the exact optimum, and no LQR output names the cart-pole's", "[lqr]") {
  Config cfg = load_config(std::string(PGBENCH_SOURCE_DIR) + "/presets/lqr/dean.json",
                           {"protocol.episodes=400", "protocol.repeats=2"});
  resolve(cfg);
  validate(cfg);
  const auto plant = make_plant(cfg);
  const auto levels = plant->levels(cfg.protocol.test_steps);
  REQUIRE(levels.size() == 2);
  // J* = 11.5744 on the Dean et al. LQR over 100 steps, by an independent numpy implementation
  // (issue 26); the levels are 10% and 1% above it
  CHECK(levels[0].name == "gap_0.1");
  CHECK(levels[0].value == Approx(-1.1 * 11.5744).epsilon(1e-5));
  CHECK(levels[1].name == "gap_0.01");
  CHECK(levels[1].value == Approx(-1.01 * 11.5744).epsilon(1e-5));
  const TrainOutput out = train(cfg, 2);
  REQUIRE(out.summary.reached.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(out.summary.reached[k].name == levels[k].name);
    CHECK(out.summary.reached[k].episode == first_reaching(out.curve, levels[k].value));
  }
  const std::string result = dump_json(train_result_json(cfg, out, RunContext{}));
  const std::vector<SweepExperiment> ex{{"dean", cfg, ""}};
  const std::string csv = sweep_summary_csv(ex, {digest_of(out)});
  const std::string md = sweep_summary_markdown(ex, {digest_of(out)});
  for (const std::string* text : {&result, &csv, &md}) {
    CHECK(text->find("-120") == std::string::npos);
    CHECK(text->find("-80") == std::string::npos);
  }
  CHECK(result.find("\"gap_0.1\"") != std::string::npos);
  CHECK(csv.find(",episodes_to_gap_0.1,episodes_to_gap_0.01,") != std::string::npos);
  CHECK(md.find("| gap_0.1 | gap_0.01 |") != std::string::npos);
  // protocol.levels replaces them for one run, named by their values
  cfg.protocol.levels = {-20.0, -13.0};
  validate(cfg);
  const CurveSummary own = aggregate_runs(cfg, out.runs).summary;
  REQUIRE(own.reached.size() == 2);
  CHECK(own.reached[0].name == "-20");
  CHECK(own.reached[1].name == "-13");
  CHECK(own.reached[1].episode == first_reaching(out.curve, -13.0));
  cfg.protocol.levels = {-20.0, -20.0};
  CHECK_THROWS_AS(validate(cfg), ConfigError);
}

TEST_CASE("lqr: a test cost beyond 1e6 times the initial one is a diverged run, counted with an infinite gap",
          "[lqr]") {
  const Lqr plant(LqrConfig{});
  CHECK_FALSE(plant.return_diverged(-1.0e8, -108.0));
  CHECK(plant.return_diverged(-1.09e8, -108.0));
  CHECK(plant.return_diverged(NAN, -108.0));
  CHECK(plant.return_diverged(-INFINITY, -108.0));
  CHECK_FALSE(plant.return_diverged(-5.0, 0.0));  // a zero initial cost bounds nothing
  // the poles' returns are bounded: only a non-finite one diverges
  Config cp;
  resolve(cp);
  CHECK_FALSE(make_plant(cp)->return_diverged(-1e300, -200.0));
  CHECK(make_plant(cp)->return_diverged(NAN, -200.0));

  // issue 24's case: VPG-Rprop on the Dean et al. LQR under seed 1000 goes from -108 to -5.5e15
  // with gains below 2 (an unstable closed loop) and was reported `ok` with a null gap
  Config cfg = load_config(std::string(PGBENCH_SOURCE_DIR) + "/presets/lqr/dean.json",
                           {"estimator.method=vpg", "updater.name=rprop", "protocol.seed=1000", "protocol.repeats=1"});
  resolve(cfg);
  validate(cfg);
  const TrainOutput out = train(cfg, 1);
  const RunResult& r = out.runs.front();
  REQUIRE(r.diverged);
  CHECK(r.final_params.allFinite());
  CHECK(r.diverged_at_episode > 0);
  CHECK(r.episodes_used == r.diverged_at_episode);  // learning stopped at the evaluation that saw it
  std::size_t at = 0;
  while (r.eval_episodes[at] < r.diverged_at_episode) {
    CHECK(std::abs(r.eval_costs[at]) <= 1e6 * std::abs(r.eval_costs.front()));  // not before
    ++at;
  }
  CHECK(std::abs(r.eval_costs[at]) > 1e6 * std::abs(r.eval_costs.front()));
  for (std::size_t i = at; i < r.eval_costs.size(); ++i) CHECK(r.eval_costs[i] == r.eval_costs[at]);  // kept
  const Json j = Json::parse(dump_json(train_result_json(cfg, out, RunContext{})));                   // as written
  const Json& run = j.at("runs").at(0);
  CHECK(run.at("status") == "diverged");
  CHECK(run.at("diverged_at_episode") == r.diverged_at_episode);
  CHECK(run.at("optimality_gap").is_null());  // +inf: never left out
  CHECK(run.at("final_exact_cost").is_number());
  const Json& gap = j.at("summary").at("optimality_gap");
  CHECK(gap.at("runs") == 1);
  CHECK(gap.at("infinite") == 1);
  CHECK(gap.at("mean").is_null());
  CHECK(gap.at("iqm").is_null());
}
