// pgbench tune (sweep/tune.hpp, io/tune_picks.hpp): the tune file's checks (an equal budget, log
// grids within their bounds), the pick rule, the extension of a grid at its edge by its own log
// step, the picks file's reader, and a whole tuning that extends, resumes and records it.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "config/load.hpp"
#include "core/error.hpp"
#include "io/tune_picks.hpp"
#include "stats/aggregate.hpp"
#include "sweep/tune.hpp"
#include "test_support.hpp"

using namespace pgbench;
using pgbench::testing::fresh_temp_dir;
using pgbench::testing::read_text;
using pgbench::testing::run_shell;
namespace fs = std::filesystem;

namespace {

const char* kSpec = R"({
  "description": "two methods on the double integrator",
  "configurations": 4,
  "base": {"plant": {"name": "lqr", "states": 2, "inputs": 1, "A": [1, 1, 0, 1], "B": [0, 1], "Q": [1, 0, 0, 1],
           "R": [1], "W": [1e-4, 0, 0, 1e-4], "mu0": [-1, 0], "S0": [0, 0, 0, 0]},
           "protocol": {"episodes": 200, "train_steps": 10, "test_steps": 10, "eval_every": 100}},
  "set": {"protocol.repeats": 2, "protocol.seed": 1000},
  "methods": [
    {"name": "vpg-rprop", "preset": {"estimator": {"method": "vpg"}, "updater": {"name": "rprop"}},
     "keys": [{"key": "updater.rprop.delta0", "values": [0.0001, 0.000316], "bounds": [1e-5, 1],
               "tied": {"updater.rprop.delta_min": 0.1, "updater.rprop.delta_max": 50}},
              {"key": "policy.sigma", "values": [1, 3.16], "bounds": [0.01, 3.16]}]},
    {"name": "cmaes", "preset": {"estimator": {"method": "cmaes"}},
     "keys": [{"key": "estimator.cmaes.population", "values": [5, 10, 20, 25], "bounds": [5, 25]}]}
  ]
})";

fs::path write_spec(const fs::path& dir, const std::string& text) {
  const fs::path p = dir / "tune.json";
  std::ofstream(p) << text;
  return p;
}

std::string spec_error(const std::string& text) {
  const fs::path d = fresh_temp_dir("pgbench-tune-spec");
  try {
    read_tune_spec(write_spec(d, text).string());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  REQUIRE(i != std::string::npos);
  return s.replace(i, from.size(), to);
}

TuneKey key(std::vector<double> values, double lo, double hi, bool integer = false) {
  TuneKey k;
  k.key = "updater.lr";
  k.values = std::move(values);
  k.lo = lo;
  k.hi = hi;
  k.integer = integer;
  return k;
}

}  // namespace

TEST_CASE("tune: a tune file gives every method the same number of configurations on log grids", "[tune]") {
  const fs::path d = fresh_temp_dir("pgbench-tune-read");
  const TuneSpec s = read_tune_spec(write_spec(d, kSpec).string());
  REQUIRE(s.methods.size() == 2);
  CHECK(s.configurations == 4);
  CHECK(s.methods[0].keys[0].tied.size() == 2);
  CHECK_FALSE(s.methods[0].keys[0].integer);
  CHECK(s.methods[1].keys[0].integer);
  CHECK(grid_of(s.methods[0]).size() == 4);
  CHECK(grid_of(s.methods[0])[1] == std::vector<double>{0.0001, 3.16});  // the first key outermost
  CHECK(tune_experiment_name(s.methods[0], {0.0001, 3.16}) == "vpg-rprop@1e-04_3.16");
  // the generated sweep: presets inline, the tuned keys and the keys tied to them set
  const Json sweep = tune_sweep_json(s);
  REQUIRE(sweep.at("experiments").size() == 8);
  const Json& set = sweep.at("experiments")[1].at("set");
  CHECK(set.at("updater.rprop.delta_min") == 1e-05);
  CHECK(set.at("updater.rprop.delta_max") == 0.005);
  CHECK(sweep.at("experiments")[4].at("set").at("estimator.cmaes.population").is_number_integer());

  // refused, each with the JSON pointer of what is wrong
  CHECK_THAT(spec_error(replaced(kSpec, "[5, 10, 20, 25]", "[5, 10, 20]")),
             Catch::Contains("/methods/1/keys") && Catch::Contains("3 configurations, not the file's 4"));
  CHECK_THAT(spec_error(replaced(kSpec, "[1, 3.16]", "[3.16, 1]")),
             Catch::Contains("/methods/0/keys/1/values/1") && Catch::Contains("ascending"));
  CHECK_THAT(spec_error(replaced(kSpec, "[1, 3.16]", "[0, 3.16]")), Catch::Contains("positive"));
  CHECK_THAT(spec_error(replaced(kSpec, "\"bounds\": [0.01, 3.16]", "\"bounds\": [0.01, 3]")),
             Catch::Contains("/methods/0/keys/1/bounds"));
  CHECK_THAT(spec_error(replaced(kSpec, "\"configurations\": 4", "\"configurations\": 4, \"budget\": 1")),
             Catch::Contains("/budget") && Catch::Contains("unknown key"));
  CHECK_THAT(spec_error(replaced(kSpec, "\"name\": \"cmaes\"", "\"name\": \"vpg-rprop\"")),
             Catch::Contains("/methods/1/name"));
  CHECK_THAT(spec_error(replaced(kSpec, "\"name\": \"cmaes\"", "\"name\": \"cma@es\"")), Catch::Contains("'@'"));
  CHECK_THAT(spec_error(replaced(kSpec, "\"protocol.repeats\": 2", "\"protocol.repeats\": 2, \"policy.sigma\": 1")),
             Catch::Contains("/methods/0/keys/1") && Catch::Contains("also set"));
  CHECK_THAT(spec_error(replaced(kSpec, "\"updater.rprop.delta_max\": 50", "\"policy.sigma\": 50")),
             Catch::Contains("which another key of the method"));
}

TEST_CASE("tune: a pick at an edge extends its key by the grid's own log step, up to a bound or the cap", "[tune]") {
  TuneMethod m;
  m.name = "m";
  m.keys = {key({0.316, 1, 3.16}, 0.05, 100)};
  // interior: nothing moves
  CHECK_FALSE(extend_grids(m, {"m@1", {1.0}, -1.0}, 4));
  CHECK(m.keys[0].edge == KeyEdge::kInterior);
  // low edge of a half-decade grid: continued on its own round numbers, 0.1 (not 0.316 / 3.162)
  CHECK(extend_grids(m, {"m@0.316", {0.316}, -1.0}, 4));
  CHECK(m.keys[0].values == std::vector<double>{0.1, 0.316, 1, 3.16});
  CHECK(m.keys[0].extended_low == 1);
  CHECK(extend_grids(m, {"m@3.16", {3.16}, -1.0}, 4));
  CHECK(m.keys[0].values.back() == 10.0);
  // the next step below 0.1 is 0.0316, under the bound 0.05: stopped there
  CHECK_FALSE(extend_grids(m, {"m@0.1", {0.1}, -1.0}, 4));
  CHECK(m.keys[0].edge == KeyEdge::kBound);
  // the cap: no more than max_extensions steps on a side
  m.keys[0].hi = 1e9;
  for (int i = 0; i < 3; ++i) CHECK(extend_grids(m, {"", {m.keys[0].values.back()}, -1.0}, 4));
  CHECK(m.keys[0].extended_high == 4);
  CHECK(m.keys[0].values.back() == 316.0);
  CHECK_FALSE(extend_grids(m, {"", {m.keys[0].values.back()}, -1.0}, 4));
  CHECK(m.keys[0].edge == KeyEdge::kCap);
  // a grid of another ratio steps by it, rounded; a whole-number key stays whole
  m.keys = {key({5, 10, 20}, 1, 100, true)};
  CHECK(extend_grids(m, {"", {20.0}, -1.0}, 4));
  CHECK(m.keys[0].values.back() == 40.0);
  // a value the method refuses (here: above 40) stops the key as a bound does
  const auto below_41 = [](const TuneMethod& t) { return t.keys[0].values.back() <= 40.0; };
  CHECK_FALSE(extend_grids(m, {"", {40.0}, -1.0}, 4, below_41));
  CHECK(m.keys[0].values == std::vector<double>{5, 10, 20, 40});
  CHECK(m.keys[0].edge == KeyEdge::kBound);
  m.keys = {key({2, 3}, 1, 100, true)};
  CHECK(extend_grids(m, {"", {2.0}, -1.0}, 4));
  CHECK(m.keys[0].values.front() == 1.0);
  m.keys = {key({1, 2}, 0.1, 100)};
  CHECK(extend_grids(m, {"", {2.0}, -1.0}, 4));
  CHECK(m.keys[0].values.back() == 4.0);
}

TEST_CASE("tune: the pick is the highest IQM of the final test cost, ties to the first, a diverged run the worst",
          "[tune]") {
  TuneMethod m;
  m.name = "m";
  m.keys = {key({1, 2, 3}, 0.1, 10)};
  std::vector<SweepExperiment> ex(3);
  std::vector<TrainOutput> out(3);
  const std::vector<std::vector<double>> finals{{-5, -4, -6, -5}, {-3, -3, -100, -3}, {-3, -3, -3, -3}};
  for (std::size_t i = 0; i < 3; ++i) {
    ex[i].name = tune_experiment_name(m, {static_cast<double>(i + 1)});
    for (const double f : finals[i]) {
      RunResult r;
      r.eval_costs = {-10.0, f};
      out[i].runs.push_back(r);
    }
  }
  // IQM of 4 repeats: the middle two; {-3, -3, -100, -3} -> -3 ties {-3, -3, -3, -3}: the first
  TunePick p = pick_of(m, ex, digests_of(out));
  CHECK(p.experiment == "m@2");
  CHECK(p.iqm_final == -3.0);
  // a non-finite final cost (a diverged LQR) counts as -inf
  out[1].runs[0].eval_costs.back() = NAN;
  out[1].runs[1].eval_costs.back() = NAN;
  p = pick_of(m, ex, digests_of(out));
  CHECK(p.experiment == "m@3");
  ex.pop_back();
  CHECK_THROWS_AS(pick_of(m, ex, digests_of(out)), ConfigError);
}

TEST_CASE("tune: fewer diverged tuning repeats rank first, so a pick's tail counts", "[tune]") {
  TuneMethod m;
  m.name = "m";
  m.keys = {key({1, 2, 3}, 0.1, 10)};
  std::vector<SweepExperiment> ex(3);
  std::vector<TrainOutput> out(3);
  // 8 repeats: the IQM drops 2 at each end, so the one diverged repeat of m@2 and m@3 is not in it
  const std::vector<std::vector<double>> finals{
      {-5, -5, -5, -5, -5, -5, -5, -5}, {-3, -3, -3, -3, -3, -3, -3, -1e9}, {-2, -2, -2, -2, -2, -2, -2, -1e9}};
  for (std::size_t i = 0; i < 3; ++i) {
    ex[i].name = tune_experiment_name(m, {static_cast<double>(i + 1)});
    for (const double f : finals[i]) {
      RunResult r;
      r.eval_costs = {-10.0, f};
      r.diverged = f < -1e6;
      out[i].runs.push_back(r);
    }
  }
  TunePick p = pick_of(m, ex, digests_of(out));
  CHECK(p.experiment == "m@1");  // the only configuration that never diverged, at a worse IQM
  CHECK(p.iqm_final == -5.0);
  CHECK(p.diverged == 0);
  // once every configuration diverged in one repeat, the IQM decides among them
  out[0].runs[7].diverged = true;
  p = pick_of(m, ex, digests_of(out));
  CHECK(p.experiment == "m@3");
  CHECK(p.diverged == 1);
  // the rule itself: the count first, then the IQM; a NaN final counts as -inf
  CHECK(ranks_above({0, -100.0}, {1, -1.0}));
  CHECK_FALSE(ranks_above({1, -1.0}, {1, -1.0}));
  const std::vector<double> nan_finals{NAN, NAN, NAN, NAN};
  CHECK(tuning_score(nan_finals, 0).iqm_final == -INFINITY);
}

TEST_CASE("tune: the picks file reads back, and a pick off its grid or under another name is refused", "[tune]") {
  TunePicks p;
  p.spec = "tune.json";
  p.configurations = 3;
  p.max_extensions = 4;
  TuneKey k = key({0.1, 0.316, 1, 3.16}, 0.01, 10);
  k.extended_low = 1;
  k.tied = {{"updater.rprop.delta_min", 0.1}};
  p.methods.push_back({"vpg-gd", "vpg-gd.json", 4, {k}, {"vpg-gd@0.1", {0.1}, -INFINITY, 2}});
  const Json j = to_json(p);
  const TunePicks back = parse_tune_picks(j, "picks.json");
  REQUIRE(back.methods.size() == 1);
  CHECK(back.methods[0].keys[0].values == k.values);
  CHECK(back.methods[0].keys[0].extended_low == 1);
  CHECK(back.methods[0].keys[0].tied == k.tied);
  CHECK(back.methods[0].pick.iqm_final == -INFINITY);  // written null
  CHECK(back.methods[0].pick.diverged == 2);
  CHECK(to_json(back) == j);
  const auto error = [&](const char* pointer, const Json& v) {
    Json bad = j;
    bad[Json::json_pointer(pointer)] = v;
    try {
      parse_tune_picks(bad, "picks.json");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK_THAT(error("/methods/0/pick/values/0", 0.2), Catch::Contains("/methods/0/pick/values/0"));
  CHECK_THAT(error("/methods/0/pick/experiment", "vpg-gd@0.316"), Catch::Contains("vpg-gd@0.1"));
  CHECK_THAT(error("/methods/0/configurations", 9), Catch::Contains("/methods/0/configurations"));
  CHECK_THAT(error("/methods/0/keys/0/extended_low", 4), Catch::Contains("extended_low"));
  CHECK_THAT(error("/methods/0/keys/0/edge", "outside"), Catch::Contains("/methods/0/keys/0/edge"));
  CHECK_THAT(error("/format", "pgbench-tune/1"), Catch::Contains("/format"));  // picked by the IQM alone
  CHECK_THAT(error("/methods/0/pick/diverged", -1), Catch::Contains("/methods/0/pick/diverged"));
  CHECK_THAT(error("/methods/0/keys/0/values/1", 0.05), Catch::Contains("ascending"));
}

TEST_CASE("tune: a whole tuning extends the grids at their edges, records them, and resumes with nothing to run",
          "[tune][cli]") {
  const fs::path d = fresh_temp_dir("pgbench-tune-run");
  const fs::path spec = write_spec(d, kSpec);
  const std::string cmd =
      std::string(PGBENCH_EXE) + " tune " + spec.string() + " -o " + (d / "out").string() + " --threads 2";
  const auto first = run_shell(cmd, d);
  INFO(first.err);
  REQUIRE(first.code == 0);
  // an extension round replaces the round before, and says so once, with no warning
  CHECK_THAT(first.err, Catch::Contains("replaced the results of its previous round") && !Catch::Contains("warning"));
  const TunePicks p = read_tune_picks((d / "out" / "picks.json").string());
  REQUIRE(p.methods.size() == 2);
  for (const auto& m : p.methods) {
    CHECK(m.configurations >= 4);
    // every pick is interior, or its key stopped at a bound or the cap, as recorded
    for (std::size_t i = 0; i < m.keys.size(); ++i) {
      const auto& k = m.keys[i];
      const bool edge = m.pick.values[i] == k.values.front() || m.pick.values[i] == k.values.back();
      CHECK(edge == (k.edge != KeyEdge::kInterior));
      CHECK(fs::exists(d / "out" / (m.pick.experiment + ".json")));
    }
  }
  // CMA-ES's grid [5, 25] spans its bounds: never extended
  CHECK(p.methods[1].configurations == 4);
  // the sweep's results are the final round's: one result file per configuration run
  const Json index = read_json_file((d / "out" / "index.json").string());
  CHECK(index.at("experiments").size() ==
        static_cast<std::size_t>(p.methods[0].configurations + p.methods[1].configurations));
  // a second run finds every job done, and writes the same picks
  const std::string before = read_text(d / "out" / "picks.json");
  const auto again = run_shell(cmd, d);
  REQUIRE(again.code == 0);
  CHECK_THAT(again.err, Catch::Contains("0 to run"));
  // in every round: the job files of the extensions survive the first round's sweep
  CHECK_FALSE(std::regex_search(again.err, std::regex("[1-9][0-9]* to run")));
  CHECK(read_text(d / "out" / "picks.json") == before);
  // a user's file named picks.json is never overwritten
  const fs::path other = d / "other";
  fs::create_directories(other);
  std::ofstream(other / "picks.json") << "mine";
  CHECK(run_shell(cmd.substr(0, cmd.find(" -o ")) + " -o " + other.string(), d).code == 73);
  CHECK(read_text(other / "picks.json") == "mine");
  fs::remove_all(d);
}
