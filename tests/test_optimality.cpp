// report/optimality: the per-repeat optimality gap against the LQR's exact figures carried by
// the results, or against a `pgbench optimum` file found for the same task, paired by repeat.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "config/load.hpp"
#include "core/error.hpp"
#include "core/file_kind.hpp"
#include "io/context.hpp"
#include "registry/registry.hpp"
#include "report/optimality.hpp"
#include "stats/aggregate.hpp"
#include "test_support.hpp"

using namespace pgbench;
using namespace pgbench::report;
using pgbench::testing::fresh_temp_dir;

namespace {
// the whole resolved config of a task, as result and optimum files echo it
Json task_config(std::uint64_t seed, double noise = 0.0) {
  Config c;
  apply_json(Json{{"plant", {{"name", "cartpole"}, {"noise_level", noise}}},
                  {"init", {{"kind", "random_stabilising"}}},
                  {"protocol", {{"seed", seed}, {"test_episodes", 50}, {"test_steps", 500}, {"repeats", 2}}}},
             c, "test");
  resolve(c);
  validate(c);
  return to_json(c);
}
Experiment experiment(const Json& config, const std::vector<double>& finals) {
  Experiment x;
  x.name = "x";
  x.file.doc = {{"config", config}};
  for (std::size_t k = 0; k < finals.size(); ++k) {
    ResultRun r;
    r.run.repeat = static_cast<int>(k);
    r.run.eval_episodes = {0, 100};
    r.run.eval_costs = {-250.0, finals[k]};
    x.file.runs.push_back(r);
  }
  return x;
}
// version 2 (the envelope, runs[] with their restarts), or version 1 (repeats[] with runs[])
Json optimum_file(const Json& config, const std::vector<double>& costs, int version = 2) {
  const bool v2 = version >= 2;
  Json per = Json::array();
  for (std::size_t r = 0; r < costs.size(); ++r)
    per.push_back({{"repeat", r},
                   {"gains", {1.0, 2.0, 3.0, 4.0}},
                   {"cost", costs[r]},
                   {"restart_cost_std", 0.0},
                   {v2 ? "restarts" : "runs", Json::array()}});
  Json j = v2 ? envelope(FileKind::kOptimum) : Json::object();
  j["context"] = context_json(RunContext{});
  j["config"] = config;
  j["exact"] = false;
  j["budget"] = {{"restarts", 2}, {"evaluations_per_restart", 5000}, {"sigma0", 0.5}, {"lqr_start", true}};
  j[v2 ? "runs" : "repeats"] = per;
  j["mean_cost"] = -45.0;
  return j;
}
}  // namespace

TEST_CASE("optimality: gaps against an optimum file are (J_best - J_final) / |J_best|, per repeat", "[optimality]") {
  const auto d = fresh_temp_dir("optimality");
  { std::ofstream(d / "opt.json") << optimum_file(task_config(1), {-40.0, -50.0}).dump(); }
  const auto optima = load_optima(std::vector<std::string>{(d / "opt.json").string()});
  REQUIRE(optima.size() == 1);
  CHECK(optima[0].costs == std::vector<double>{-40.0, -50.0});
  CHECK(optima[0].budget == "2 CMA-ES restarts x 5,000 evaluations");
  // version 1 (no envelope) listed repeats[]: read; repeats[] under a version 2 envelope is not
  { std::ofstream(d / "v1.json") << optimum_file(task_config(1), {-40.0, -50.0}, 1).dump(); }
  CHECK(load_optima(std::vector<std::string>{(d / "v1.json").string()}).at(0).costs == optima[0].costs);
  {
    Json bad = optimum_file(task_config(1), {-40.0, -50.0});
    bad["repeats"] = bad["runs"];
    bad.erase("runs");
    std::ofstream(d / "bad.json") << bad.dump();
  }
  CHECK_THROWS_WITH(load_optima(std::vector<std::string>{(d / "bad.json").string()}),
                    Catch::Contains("/repeats") || Catch::Contains("/runs"));
  // by hand: (-40 - -60)/40 = 0.5 and (-50 - -50)/50 = 0
  const auto g = repeat_gaps(experiment(task_config(1), {-60.0, -50.0}), optima);
  REQUIRE(g);
  REQUIRE(g->per_repeat.size() == 2);
  CHECK(g->per_repeat[0] == Approx(0.5));
  CHECK(g->per_repeat[1] == Approx(0.0).margin(1e-15));
  CHECK(g->source == "opt.json");
  // another root seed is another test set: no gap, rather than a wrong one
  CHECK_FALSE(repeat_gaps(experiment(task_config(2), {-60.0, -50.0}), optima));
  CHECK_FALSE(repeat_gaps(experiment(task_config(1, 0.05), {-60.0, -50.0}), optima));
  // more repeats than the optimum has test sets
  CHECK_FALSE(repeat_gaps(experiment(task_config(1), {-60.0, -50.0, -45.0}), optima));
  std::filesystem::remove_all(d);
}

TEST_CASE("optimality: a plant with a closed form carries its exact gaps in the results", "[optimality]") {
  Experiment x = experiment(task_config(1), {-12.0, -13.0});
  x.file.runs[0].optimality_gap = 0.25;
  x.file.runs[1].optimality_gap = NAN;  // a diverged run (null in the file): the worst gap, never left out
  const auto g = repeat_gaps(x, {});
  REQUIRE(g);
  CHECK(g->source == "exact J(K)");
  CHECK(g->per_repeat[0] == 0.25);
  CHECK(g->per_repeat[1] == INFINITY);
  CHECK(interquartile_mean(g->per_repeat) == INFINITY);
  CHECK(gap_text(0.0534) == "0.053");
  CHECK(gap_text(NAN) == "-");
  CHECK(gap_text(INFINITY) == "inf");
  CHECK(gap_text(2.6e63) == "2.6e+63");
}

TEST_CASE("optimality: a file that is not an optimum result is refused with exit 65, naming the pointer",
          "[optimality]") {
  const auto d = fresh_temp_dir("optimality-bad");
  const auto refused = [&](const Json& doc, const std::string& what) {
    std::ofstream(d / "x.json") << doc.dump();
    INFO(doc.dump().substr(0, 300));
    CHECK_THROWS_WITH(load_optima(std::vector<std::string>{(d / "x.json").string()}), Catch::Contains(what));
    CHECK_THROWS_AS(load_optima(std::vector<std::string>{(d / "x.json").string()}), ConfigError);
  };
  refused(Json{{"runs", Json::array()}}, "not a result of pgbench optimum");
  Json o = optimum_file(task_config(1), {-40.0, -50.0});
  Json x = o;
  x["runs"].erase(1);
  refused(x, "/runs: expected an array of 2");
  x = o;
  x["runs"][0]["gains"] = {1.0};
  refused(x, "/runs/0/gains: expected an array of 4");
  x = o;
  x["runs"][1]["cost"] = "cheap";
  refused(x, "/runs/1/cost: expected a number");
  x = o;
  x["config"].erase("protocol");
  refused(x, "/config/protocol/");
  CHECK_THROWS_AS(load_optima(std::vector<std::string>{(d / "missing.json").string()}), InputError);
  std::filesystem::remove_all(d);
}
