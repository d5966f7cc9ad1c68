// The learning protocol: bookkeeping of episodes and evaluations, test-set reuse, initial
// controllers, divergence handling, and determinism across thread counts.
#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>

#include "config/load.hpp"
#include "core/error.hpp"
#include "estimators/fd.hpp"
#include "experiment/evaluate.hpp"
#include "experiment/learn.hpp"
#include "experiment/setup.hpp"
#include "experiment/train.hpp"
#include "io/results.hpp"
#include "plant/cart_pole.hpp"
#include "plant/cart_pole_config.hpp"
#include "registry/registry.hpp"
#include "runner/thread_pool.hpp"
#include "test_support.hpp"

using namespace pgbench;
using Vec4 = Eigen::Matrix<double, 4, 1>;

namespace {
Config short_config(const std::string& method, const std::string& updater, int episodes) {
  Config cfg;
  cfg.estimator.method = method;
  cfg.updater.name = updater;
  cfg.protocol.episodes = episodes;
  cfg.protocol.repeats = 3;
  resolve(cfg);
  validate(cfg);
  return cfg;
}
std::string result_without_context(const Config& cfg, const TrainOutput& out) {
  Json j = train_result_json(cfg, out, RunContext{});
  j.erase("context");
  return j.dump();
}
}  // namespace

TEST_CASE("learn: evaluation points and episode bookkeeping", "[learn]") {
  Config cfg = short_config("vpg", "rprop", 200);
  CHECK(evaluation_points(cfg.protocol) == std::vector<int>{0, 50, 100, 150, 200});
  const RunResult r = run_learning(cfg, 0);
  CHECK(r.updates == 20);
  CHECK(r.episodes_used == 200);
  CHECK(r.eval_episodes == std::vector<int>{0, 50, 100, 150, 200});
  CHECK(r.eval_costs.size() == 5);
  CHECK_FALSE(r.diverged);
  CHECK((r.final_params - r.initial_params).norm() > 0.0);
}

TEST_CASE("learn: FD's sequential variant spends 1 + 4K episodes per update", "[learn]") {
  Config cfg = short_config("fd", "rprop", 100);
  cfg.section<pgbench::FdConfig>("fd").variant = "sequential";
  cfg.section<pgbench::FdConfig>("fd").perturbations_per_parameter = 2;
  const RunResult r = run_learning(cfg, 0);
  // evaluation at 50 sees the 5 updates that end by episode 45; at 100 the 11 ending by 99
  CHECK(r.updates == 11);
  CHECK(r.episodes_used == 99);
}

TEST_CASE("learn: the first evaluation is the initial controller on the repeat's fixed test set", "[learn]") {
  Config cfg = short_config("enac", "gd", 100);
  const RunResult r = run_learning(cfg, 1);
  const CartPole plant(cfg.plant_params<pgbench::CartPoleConfig>());
  const TestSet test = make_test_set(cfg.protocol, plant, 1);
  const EvalResult ev = evaluate_controller(plant, r.initial_params.head<4>(), test.starts, test.noise_seeds, 500);
  CHECK(r.eval_costs.front() == ev.mean_cost);
  // the last evaluation reuses the same test set with the final controller
  const EvalResult last = evaluate_controller(plant, r.final_params.head<4>(), test.starts, test.noise_seeds, 500);
  CHECK(r.eval_costs.back() == last.mean_cost);
  // test sets are fixed per repeat and differ between repeats
  CHECK(make_test_set(cfg.protocol, plant, 1).starts == test.starts);
  CHECK(make_test_set(cfg.protocol, plant, 2).starts != test.starts);
  for (const auto& s : test.starts) {
    REQUIRE(s.size() == 4);
    CHECK(std::abs(s[0]) <= 0.2);
    CHECK(std::abs(s[2]) <= 0.5);
    CHECK(s[1] == 0.0);
    CHECK(s[3] == 0.0);
  }
}

TEST_CASE("learn: initial controllers", "[learn]") {
  Config cfg;
  const CartPole plant(cfg.plant_params<pgbench::CartPoleConfig>());
  const ParamLayout layout = param_layout(cfg, plant);
  Rng rng(5);
  for (int i = 0; i < 50; ++i) {
    const Vec g = draw_initial_gains(cfg, plant, layout, rng);
    REQUIRE(g.size() == 4);
    CHECK(is_stabilising(plant, g));
    for (Eigen::Index k = 0; k < 4; ++k) {
      CHECK(g(k) >= cfg.init.stab_low[static_cast<std::size_t>(k)]);
      CHECK(g(k) <= cfg.init.stab_high[static_cast<std::size_t>(k)]);
    }
  }
  CHECK(is_stabilising(plant, Vec4(30.61, 7.77, 0.45, 1.72)));
  CHECK_FALSE(is_stabilising(plant, Vec4::Zero()));
  CHECK_FALSE(is_stabilising(plant, Vec4(-30.61, -7.77, -0.45, -1.72)));
  cfg.init.kind = "zero";
  CHECK(draw_initial_gains(cfg, plant, layout, rng) == Vec4::Zero());
  cfg.init.kind = "uniform";
  const Vec u = draw_initial_gains(cfg, plant, layout, rng);
  REQUIRE(u.size() == 4);
  CHECK(u.cwiseAbs().maxCoeff() <= 50.0);
  cfg.init.kind = "fixed";
  CHECK(draw_initial_gains(cfg, plant, layout, rng) == Vec4(30.61, 7.77, 0.45, 1.72));
}

TEST_CASE("learn: the calibrated initial controllers cost about -245.7 on average", "[learn][slow]") {
  // DEVELOPERS.md pins the draw so that the mean initial test cost is close to the paper's
  Config cfg;
  cfg.protocol.episodes = 0;
  cfg.protocol.repeats = 400;
  const TrainOutput out = train(cfg, hardware_threads());
  INFO("mean initial test cost " << out.summary.initial);
  CHECK(out.summary.initial > -265.0);
  CHECK(out.summary.initial < -225.0);
}

TEST_CASE("learn: a run whose parameters blow up is recorded as diverged", "[learn]") {
  Config cfg = short_config("vpg", "gd", 100);
  cfg.updater.lr = 1e308;
  const TrainOutput out = train(cfg, 1);
  for (const auto& r : out.runs) {
    CHECK(r.diverged);
    CHECK(r.diverged_at_episode == 10);
    // a non-finite controller fails at once on every test episode: -2 * 500
    CHECK(r.eval_costs.back() == -1000.0);
  }
  const std::string text = dump_json(train_result_json(cfg, out, RunContext{}));
  CHECK(text.find("\"diverged\"") != std::string::npos);
  CHECK(text.find("NaN") == std::string::npos);
  CHECK(text.find("nan") == std::string::npos);
}

TEST_CASE("runner: parallel_for runs every job once, whatever the thread count", "[runner]") {
  for (int threads : {1, 2, 8}) {
    std::vector<int> hits(100, 0);
    parallel_for(hits.size(), threads, [&](std::size_t i) { hits[i] += 1; });
    CHECK(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; }));
  }
  CHECK_THROWS_AS(parallel_for(10, 2,
                               [](std::size_t i) {
                                 if (i == 3) throw std::runtime_error("job 3");
                               }),
                  std::runtime_error);
}

TEST_CASE("determinism: train gives identical results on 1, 2 and 8 threads and on rerun", "[determinism]") {
  for (const auto& e : method_table()) {
    if (!e.uses_updater()) continue;  // the gradient methods, each with Rprop
    INFO(e.name);
    Config cfg = short_config(e.name, "rprop", 150);
    cfg.protocol.repeats = 5;
    const std::string one = result_without_context(cfg, train(cfg, 1));
    CHECK(result_without_context(cfg, train(cfg, 2)) == one);
    CHECK(result_without_context(cfg, train(cfg, 8)) == one);
    CHECK(result_without_context(cfg, train(cfg, 2)) == one);
  }
}

TEST_CASE("determinism: every registered method, estimator and updater gives the same results on 1 and 2 threads",
          "[determinism]") {
  // every row of the tables, so that a new component is covered without editing this test
  // A short protocol (a few updates, small tests): the thread schedule is what is under test,
  // and this case runs under ASan and TSan for every plant x component row.
  const auto check = [](Config cfg) {
    cfg.protocol.episodes = 60;
    cfg.protocol.eval_every = 30;
    cfg.protocol.train_steps = 100;
    cfg.protocol.test_episodes = 8;
    cfg.protocol.test_steps = 120;
    cfg.protocol.repeats = 3;
    resolve(cfg);
    validate(cfg);
    const TrainOutput a = train(cfg, 1);
    REQUIRE(a.runs.size() == 3);
    CHECK(result_without_context(cfg, train(cfg, 2)) == result_without_context(cfg, a));
  };
  int pairs = 0;
  for (const auto& p : plant_table()) {
    for (const auto& e : method_table())
      for (const auto& u : updater_table()) {
        if (!e.uses_updater()) break;  // a gradient method with every updater
        INFO(p.name << " " << e.name << " " << u.name);
        Config cfg;
        cfg.select_plant(p.name);
        cfg.estimator.method = e.name;
        cfg.updater.name = u.name;
        cfg.protocol.episodes_per_update = 15;  // a regression on the LQR's 9 gains needs at least 11
        cfg.protocol.eval_every = 30;
        cfg.protocol.episodes = 60;
        try {
          validate(cfg);
        } catch (const ConfigError& err) {  // a pair the registry refuses (fisher-step needs scores)
          INFO(err.what());
          CHECK((std::string(u.name) == "fisher-step" && !e.stochastic));
          continue;
        }
        check(cfg);
        ++pairs;
      }
    for (const auto& m : method_table()) {
      if (m.uses_updater()) continue;  // a direct-search method, alone
      INFO(p.name << " " << m.name);
      Config cfg;
      cfg.select_plant(p.name);
      cfg.estimator.method = m.name;
      if (m.kind == MethodKind::kExternal)  // a program, the example ARS V1 (its own seed: deterministic)
        apply_set("estimator.external.command=" + pgbench::testing::example_method("random_search.py"), cfg);
      check(cfg);
    }
  }
  CHECK(pairs >= 20);
}

TEST_CASE("determinism: the root seed changes the results", "[determinism]") {
  Config cfg = short_config("vpg", "rprop", 100);
  const std::string a = result_without_context(cfg, train(cfg, 2));
  cfg.protocol.seed = 2;
  CHECK(result_without_context(cfg, train(cfg, 2)) != a);
}

namespace {
// every number of a run, compared bit for bit (NaN included)
bool same_run(const RunResult& a, const RunResult& b) {
  const auto same = [](double x, double y) {
    return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
  };
  const auto same_vec = [&](const auto& x, const auto& y) {
    if (static_cast<std::size_t>(x.size()) != static_cast<std::size_t>(y.size())) return false;
    for (std::size_t i = 0; i < static_cast<std::size_t>(x.size()); ++i)
      if (!same(x[static_cast<Eigen::Index>(i)], y[static_cast<Eigen::Index>(i)])) return false;
    return true;
  };
  std::vector<double> ca(a.eval_costs), cb(b.eval_costs);
  return a.repeat == b.repeat && a.seed == b.seed && a.diverged == b.diverged &&
         a.diverged_at_episode == b.diverged_at_episode && a.updates == b.updates &&
         a.episodes_used == b.episodes_used && a.eval_episodes == b.eval_episodes && a.stopped == b.stopped &&
         same_vec(a.initial_params, b.initial_params) && same_vec(a.final_params, b.final_params) &&
         ca.size() == cb.size() && std::equal(ca.begin(), ca.end(), cb.begin(), same);
}
}  // namespace

TEST_CASE("learn: repeats run as a group give bit for bit the results they give alone", "[learn][determinism]") {
  // every estimator, a noisy plant, a learned sigma, FD's sequential variant (9 episodes per
  // update) and gradient ascent that diverges in one repeat of the group
  struct Case {
    const char* method;
    const char* updater;
    std::vector<std::string> sets;
  };
  const std::vector<Case> cases = {
      {"vpg", "rprop", {}},
      {"vpg", "gd", {"updater.lr=1e306"}},  // repeat 3 diverges at episode 20, the others do not
      {"vpg", "gd", {"policy.learn_sigma=true", "updater.lr=2.0"}},
      {"enac", "gd", {"plant.noise_level=0.05"}},
      {"enac", "rprop", {"estimator.vpg.baseline=none"}},
      {"fd",
       "rprop",
       {"estimator.fd.variant=sequential", "estimator.fd.perturbations_per_parameter=2", "protocol.eval_every=45"}},
      {"fd", "gd", {"updater.lr=0.05", "plant.noise_level=0.02"}},
  };
  for (const auto& c : cases) {
    Config cfg = short_config(c.method, c.updater, 450);
    for (const auto& kv : c.sets) apply_set(kv, cfg);
    resolve(cfg);
    validate(cfg);
    CAPTURE(c.method, c.updater, c.sets);
    const std::vector<int> repeats = {4, 0, 3, 7, 1};
    const auto together = run_learning_group(cfg, repeats);
    REQUIRE(together.size() == repeats.size());
    if (c.sets == std::vector<std::string>{"updater.lr=1e306"}) {
      const auto diverged = std::count_if(together.begin(), together.end(), [](const auto& r) { return r.diverged; });
      CHECK(diverged == 1);  // a group in which one repeat stops training and the others go on
    }
    for (std::size_t i = 0; i < repeats.size(); ++i) {
      CAPTURE(repeats[i]);
      CHECK(same_run(together[i], run_learning(cfg, repeats[i])));
    }
  }
}

TEST_CASE("learn: make_groups covers every repeat once, in order, in balanced groups", "[learn]") {
  struct Case {
    std::size_t n;
    int threads;
    std::size_t max_size;
    std::size_t groups;
  };
  for (const Case c : {Case{20, 1, 4, 5}, Case{20, 2, 4, 6}, Case{20, 16, 4, 16}, Case{3, 8, 4, 3}, Case{1, 2, 4, 1},
                       Case{36, 2, 4, 10}, Case{7, 1, 1, 7}, Case{0, 2, 4, 0}}) {
    CAPTURE(c.n, c.threads, c.max_size);
    const auto g = make_groups(c.n, c.threads, c.max_size);
    CHECK(g.size() == c.groups);
    std::size_t next = 0, smallest = c.n, largest = 0;
    for (const auto& group : g) {
      smallest = std::min(smallest, group.size());
      largest = std::max(largest, group.size());
      for (std::size_t i : group) CHECK(i == next++);
    }
    CHECK(next == c.n);
    if (!g.empty()) {
      CHECK(largest <= c.max_size);
      CHECK(largest - smallest <= 1);
    }
  }
}
