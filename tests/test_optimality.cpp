// report/optimality: the per-repeat optimality gap against the LQR's exact figures carried by
// the results, or against a `pgbench optimum` file found for the same task, paired by repeat.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "core/error.hpp"
#include "report/optimality.hpp"
#include "test_support.hpp"

using namespace pgbench;
using namespace pgbench::report;
using pgbench::testing::fresh_temp_dir;

namespace {
Json task_config(std::uint64_t seed) {
  return Json{{"plant", {{"name", "cartpole"}, {"noise_level", 0.0}}},
              {"init", {{"kind", "random_stabilising"}}},
              {"protocol", {{"seed", seed}, {"test_episodes", 50}, {"test_steps", 500}, {"repeats", 2}}}};
}
Experiment experiment(const Json& config, const std::vector<double>& finals) {
  Experiment x;
  x.name = "x";
  Json runs = Json::array();
  for (std::size_t k = 0; k < finals.size(); ++k)
    runs.push_back({{"repeat", k}, {"curve", {{"episode", {0, 100}}, {"cost", {-250.0, finals[k]}}}}});
  x.result = {{"config", config}, {"runs", runs}};
  return x;
}
}  // namespace

TEST_CASE("optimality: gaps against an optimum file are (J_best - J_final) / |J_best|, per repeat", "[optimality]") {
  const auto d = fresh_temp_dir("optimality");
  {
    Json o{{"config", task_config(1)},
           {"exact", false},
           {"budget", {{"restarts", 2}, {"evaluations_per_restart", 5000}}},
           {"repeats", {{{"repeat", 0}, {"cost", -40.0}}, {{"repeat", 1}, {"cost", -50.0}}}}};
    std::ofstream(d / "opt.json") << o.dump();
  }
  const auto optima = load_optima(std::vector<std::string>{(d / "opt.json").string()});
  REQUIRE(optima.size() == 1);
  CHECK(optima[0].costs == std::vector<double>{-40.0, -50.0});
  CHECK(optima[0].budget == "2 CMA-ES restarts x 5,000 evaluations");
  // by hand: (-40 - -60)/40 = 0.5 and (-50 - -50)/50 = 0
  const auto g = repeat_gaps(experiment(task_config(1), {-60.0, -50.0}), optima);
  REQUIRE(g);
  REQUIRE(g->per_repeat.size() == 2);
  CHECK(g->per_repeat[0] == Approx(0.5));
  CHECK(g->per_repeat[1] == Approx(0.0).margin(1e-15));
  CHECK(g->source == "opt.json");
  // another root seed is another test set: no gap, rather than a wrong one
  CHECK_FALSE(repeat_gaps(experiment(task_config(2), {-60.0, -50.0}), optima));
  Json noisy = task_config(1);
  noisy["plant"]["noise_level"] = 0.05;
  CHECK_FALSE(repeat_gaps(experiment(noisy, {-60.0, -50.0}), optima));
  // more repeats than the optimum has test sets
  CHECK_FALSE(repeat_gaps(experiment(task_config(1), {-60.0, -50.0, -45.0}), optima));
  std::filesystem::remove_all(d);
}

TEST_CASE("optimality: a plant with a closed form carries its exact gaps in the results", "[optimality]") {
  Experiment x = experiment(task_config(1), {-12.0, -13.0});
  x.result["runs"][0]["optimality_gap"] = 0.25;
  x.result["runs"][1]["optimality_gap"] = nullptr;  // a run whose gains ran off
  const auto g = repeat_gaps(x, {});
  REQUIRE(g);
  CHECK(g->source == "exact J(K)");
  CHECK(g->per_repeat[0] == 0.25);
  CHECK(std::isnan(g->per_repeat[1]));
  CHECK(gap_text(0.0534) == "0.053");
  CHECK(gap_text(NAN) == "-");
  CHECK(gap_text(2.6e63) == "2.6e+63");
}

TEST_CASE("optimality: a file that is not an optimum result is refused", "[optimality]") {
  const auto d = fresh_temp_dir("optimality-bad");
  std::ofstream(d / "x.json") << R"({"runs": []})";
  CHECK_THROWS_AS(load_optima(std::vector<std::string>{(d / "x.json").string()}), InputError);
  std::filesystem::remove_all(d);
}
