// pgbench compare: exact and statistical comparison of result documents, config refusal, and
// the command's exit codes (0 no regression, 1 regression, 2 usage or input error).
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "compare/compare.hpp"
#include "config/load.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "registry/registry.hpp"
#include "registry/run_config.hpp"
#include "test_support.hpp"

namespace {

using pgbench::CompareOptions;
using pgbench::Json;
using pgbench::ResultDoc;
using pgbench::ResultSet;

// A result document with the given per-repeat curves (evaluation every 50 episodes).
Json result_doc(const std::vector<std::vector<double>>& costs) {
  pgbench::Config cfg;
  pgbench::resolve(cfg);
  cfg.protocol.repeats = static_cast<int>(costs.size());
  cfg.protocol.episodes = 50 * static_cast<int>(costs.empty() ? 0 : costs[0].size() - 1);
  Json j;
  j["context"] = {{"started_utc", "now"}};
  j["config"] = pgbench::to_json(cfg);
  Json runs = Json::array();
  for (std::size_t k = 0; k < costs.size(); ++k) {
    Json ep = Json::array();
    for (std::size_t p = 0; p < costs[k].size(); ++p) ep.push_back(50 * p);
    runs.push_back({{"repeat", k}, {"curve", {{"episode", ep}, {"cost", costs[k]}}}});
  }
  j["runs"] = runs;
  return j;
}

// the cart-pole's levels, which these documents' curves cross
std::vector<pgbench::Level> levels() { return {pgbench::absolute_level(-120.0), pgbench::absolute_level(-80.0)}; }

ResultSet single(const Json& doc) {
  return ResultSet{false, "x.json", {ResultDoc{"run", "x.json", doc, doc.at("config"), levels()}}};
}

// n repeats whose curves rise from -240 to a final cost drawn around `final_mean`.
Json learned(int n, double final_mean, std::uint64_t seed) {
  pgbench::Rng rng(seed);
  std::vector<std::vector<double>> c;
  for (int k = 0; k < n; ++k) {
    const double f = final_mean + 5.0 * rng.normal();
    c.push_back({-240.0, -160.0, -110.0, f});
  }
  return result_doc(c);
}

}  // namespace

TEST_CASE("compare: exact mode finds every changed number and ignores the context", "[compare]") {
  const Json a = result_doc({{-240, -120, -90}, {-250, -130, -70}});
  Json b = a;
  b["context"]["started_utc"] = "later";
  CompareOptions o;
  auto r = pgbench::compare_results(single(b), single(a), o);
  CHECK_FALSE(r.regression);
  REQUIRE(r.experiments.size() == 1);
  CHECK(r.experiments[0].values_differing == 0);
  CHECK(r.experiments[0].values_compared > 6);

  b["runs"][1]["curve"]["cost"][2] = -70.001;
  r = pgbench::compare_results(single(b), single(a), o);
  CHECK(r.regression);
  REQUIRE(r.experiments[0].listed.size() == 1);
  CHECK(r.experiments[0].listed[0].pointer == "/runs/1/curve/cost/2");
  CHECK(r.experiments[0].max_abs_diff == Approx(0.001));
  o.tolerance = 0.01;  // within tolerance
  CHECK_FALSE(pgbench::compare_results(single(b), single(a), o).regression);

  // a missing run is a difference too
  b["runs"].erase(1);
  CHECK(pgbench::compare_results(single(b), single(a), o).regression);
}

TEST_CASE("compare: configs that differ are refused unless each key is allowed", "[compare]") {
  const Json a = result_doc({{-240, -120}});
  Json b = a;
  b["config"]["updater"]["lr"] = 0.5;
  b["config"]["plant"]["noise_level"] = 0.05;
  CompareOptions o;
  try {
    pgbench::compare_results(single(b), single(a), o);
    FAIL("expected a UsageError");
  } catch (const pgbench::UsageError& e) {
    const std::string m = e.what();
    CHECK(m.find("/updater/lr") != std::string::npos);
    CHECK(m.find("/plant/noise_level") != std::string::npos);
    CHECK(m.find("--allow-diff") != std::string::npos);
    CHECK(m.find('\n') == std::string::npos);  // one line
  }
  o.allow_diff = {"updater.lr"};
  CHECK_THROWS_AS(pgbench::compare_results(single(b), single(a), o), pgbench::UsageError);
  o.allow_diff = {"updater.lr", "/plant"};  // a pointer prefix covers the section
  const auto r = pgbench::compare_results(single(b), single(a), o);
  CHECK_FALSE(r.regression);
  CHECK(r.experiments[0].config.size() == 2);
  o.allow_diff = {"updater.l"};  // a prefix must end at a key boundary
  CHECK_THROWS_AS(pgbench::compare_results(single(b), single(a), o), pgbench::UsageError);
}

TEST_CASE("compare: a sweep and a single run are refused, sweeps compare the experiments they share", "[compare]") {
  const Json a = result_doc({{-240, -120}});
  const ResultSet sweep{true,
                        "s",
                        {ResultDoc{"e1", "e1.json", a, a.at("config"), levels()},
                         ResultDoc{"e2", "e2.json", a, a.at("config"), levels()}}};
  const ResultSet other{true, "t", {ResultDoc{"e1", "e1.json", a, a.at("config"), levels()}}};
  const ResultSet apart{true, "u", {ResultDoc{"e3", "e3.json", a, a.at("config"), levels()}}};
  CompareOptions o;
  CHECK_THROWS_AS(pgbench::compare_results(single(a), sweep, o), pgbench::UsageError);
  // e1 is compared, e2 listed as only in the reference, and the verdict says it covers one
  const auto r = pgbench::compare_results(other, sweep, o);
  REQUIRE(r.experiments.size() == 1);
  CHECK(r.experiments[0].name == "e1");
  CHECK(r.only_ref == std::vector<std::string>{"e2"});
  CHECK(r.only_new.empty());
  const std::string text = pgbench::format_compare_report(r, o);
  CHECK(text.find("not compared: e2 (only in s)") != std::string::npos);
  CHECK(text.find("result: no regression in the 1 shared experiments; 1 of the reference's was not compared") !=
        std::string::npos);
  CHECK(pgbench::compare_results(sweep, other, o).only_new == std::vector<std::string>{"e2"});
  // no experiment in common: nothing to compare
  CHECK_THROWS_WITH(pgbench::compare_results(apart, other, o), Catch::Contains("share no experiment"));
  CHECK_FALSE(pgbench::compare_results(sweep, sweep, o).regression);
}

TEST_CASE("compare: an allowed seed is not a difference: stat takes two seeds, exact skips the runs' seeds",
          "[compare]") {
  Json a = result_doc({{-240, -120}, {-250, -130}});
  Json b = a;
  b["config"]["protocol"]["seed"] = 2;
  for (std::size_t k = 0; k < 2; ++k) {
    a["runs"][k]["seed"] = 100 + k;
    a["runs"][k]["seed_text"] = std::to_string(100 + k);
    b["runs"][k]["seed"] = 200 + k;
    b["runs"][k]["seed_text"] = std::to_string(200 + k);
  }
  CompareOptions o;
  CHECK_THROWS_WITH(pgbench::compare_results(single(b), single(a), o), Catch::Contains("/protocol/seed"));
  o.allow_diff = {"protocol.seed"};
  const auto r = pgbench::compare_results(single(b), single(a), o);
  CHECK(r.experiments[0].values_differing == 0);  // the seeds each run echoes are not listed
  CHECK_FALSE(r.regression);
  b["runs"][0]["curve"]["cost"][1] = -121.0;  // a real difference still is
  CHECK(pgbench::compare_results(single(b), single(a), o).experiments[0].listed.at(0).pointer ==
        "/runs/0/curve/cost/1");
  // stat: repeats are samples, so another root seed needs no --allow-diff
  CompareOptions s;
  s.mode = "stat";
  Json c = learned(20, -60.0, 1), d = learned(20, -60.0, 2);
  c["config"]["protocol"]["seed"] = 7;
  CHECK_NOTHROW(pgbench::compare_results(single(c), single(d), s));
}

TEST_CASE("compare: stat mode flags a worse method, passes a better one and an equal one", "[compare]") {
  CompareOptions o;
  o.mode = "stat";
  const Json ref = learned(20, -60.0, 1);
  SECTION("worse by 20 cost units: a regression in best and final") {
    const auto r = pgbench::compare_results(single(learned(20, -80.0, 2)), single(ref), o);
    CHECK(r.regression);
    int regressions = 0;
    for (const auto& t : r.tests) {
      if (t.metric == "best" || t.metric == "final") CHECK(t.verdict == "regression");
      regressions += t.verdict == "regression" ? 1 : 0;
    }
    CHECK(regressions >= 2);
    CHECK(r.warnings.empty());
    // the bootstrap decision agrees
    o.test = "bootstrap";
    CHECK(pgbench::compare_results(single(learned(20, -80.0, 2)), single(ref), o).regression);
    // a worsening below --min-effect is not a regression
    o.min_effect = 50.0;
    CHECK_FALSE(pgbench::compare_results(single(learned(20, -80.0, 2)), single(ref), o).regression);
  }
  SECTION("better by 20: reported, not a regression") {
    const auto r = pgbench::compare_results(single(learned(20, -40.0, 3)), single(ref), o);
    CHECK_FALSE(r.regression);
    bool improvement = false;
    for (const auto& t : r.tests) improvement = improvement || t.verdict == "improvement";
    CHECK(improvement);
  }
  SECTION("the same distribution, other seeds: no regression") {
    CHECK_FALSE(pgbench::compare_results(single(learned(20, -60.0, 4)), single(ref), o).regression);
  }
  SECTION("few repeats: a warning") {
    const auto r = pgbench::compare_results(single(learned(5, -60.0, 5)), single(learned(5, -60.0, 6)), o);
    REQUIRE(r.warnings.size() == 1);
    CHECK(r.warnings[0].find("fewer than 9") != std::string::npos);
  }
}

TEST_CASE("compare: episodes-to-level metrics rank repeats that never reach the level last", "[compare]") {
  CompareOptions o;
  o.mode = "stat";
  o.metrics = {"to_-120"};
  std::vector<std::vector<double>> fast, slow;
  for (int k = 0; k < 12; ++k) {
    fast.push_back({-240, -110, -90});   // reaches -120 at 50
    slow.push_back({-240, -200, -150});  // never
  }
  const auto r = pgbench::compare_results(single(result_doc(slow)), single(result_doc(fast)), o);
  REQUIRE(r.tests.size() == 1);
  CHECK(r.tests[0].new_unreached == 12);
  CHECK(r.tests[0].ref_unreached == 0);
  CHECK(r.tests[0].new_values[0] == 150.0);  // one evaluation interval past the end (100 + 50)
  CHECK(r.tests[0].verdict == "regression");
  CHECK_FALSE(r.tests[0].higher_is_better);
}

namespace {

int run_exit_code(const std::string& args) {
  const std::string cmd = std::string(PGBENCH_EXE) + " -q " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("compare: exit codes of the command on real result files", "[compare]") {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("pgbench_compare_" + std::to_string(getpid()));
  fs::create_directories(d);
  const std::string a = (d / "a.json").string(), b = (d / "b.json").string();
  const std::string train = "train --method vpg --update rprop --seeds 2 --episodes 100 -o ";
  REQUIRE(run_exit_code(train + a + " --threads 1") == 0);
  REQUIRE(run_exit_code(train + b + " --threads 2") == 0);
  CHECK(run_exit_code("compare " + b + " " + a) == 0);
  // a changed learning rate is refused (2), and allowed it is a difference (1)
  const std::string c = (d / "c.json").string();
  REQUIRE(run_exit_code(train + c + " --set updater.rprop.delta0=0.2") == 0);
  CHECK(run_exit_code("compare " + c + " " + a) == 2);
  CHECK(run_exit_code("compare " + c + " " + a + " --allow-diff updater.rprop.delta0") == 1);
  // input errors are 2
  CHECK(run_exit_code("compare " + (d / "missing.json").string() + " " + a) == 2);
  { std::ofstream(d / "bad.json") << "{\"config\": "; }
  CHECK(run_exit_code("compare " + (d / "bad.json").string() + " " + a) == 2);
  CHECK(run_exit_code("compare " + a + " " + a + " --metric to_x --mode stat") == 2);
  CHECK(run_exit_code("compare " + a + " " + a + " --mode fuzzy") == 2);
  // --json writes the comparison
  REQUIRE(run_exit_code("compare " + b + " " + a + " --mode stat --json " + (d / "cmp.json").string()) == 0);
  const Json j = Json::parse(pgbench::testing::read_text(d / "cmp.json"));
  CHECK(j.at("regression") == false);
  CHECK(j.at("tests").size() == 4);
  fs::remove_all(d);
}

TEST_CASE("compare: repeats with the same seeds are paired, and a uniform 30% worsening is a regression", "[compare]") {
  // 10 repeats whose final costs spread widely across seeds; the new side is the same result with
  // every cost 30% worse. Unpaired, the spread hides it; paired by seed, every repeat got worse.
  std::vector<std::vector<double>> ref_costs, new_costs;
  for (int k = 0; k < 10; ++k) {
    const double f = -40.0 - 8.0 * k;
    ref_costs.push_back({-240.0, -160.0, -110.0, f});
    new_costs.push_back({-240.0 * 1.3, -160.0 * 1.3, -110.0 * 1.3, f * 1.3});
  }
  Json ref = result_doc(ref_costs), worse = result_doc(new_costs);
  for (int k = 0; k < 10; ++k) {
    ref["runs"][static_cast<std::size_t>(k)]["seed"] = 1000 + k;
    worse["runs"][static_cast<std::size_t>(k)]["seed"] = 1000 + k;
  }
  CompareOptions o;
  o.mode = "stat";
  o.metrics = {"best", "final"};
  const auto paired = pgbench::compare_results(single(worse), single(ref), o);
  CHECK(paired.regression);
  for (const auto& t : paired.tests) {
    CHECK(t.paired);
    CHECK(t.verdict == "regression");
    CHECK(t.wsr.p_less == Approx(1.0 / 1024.0));  // all 10 differences negative
  }
  CHECK(pgbench::format_compare_report(paired, o).find("Wilcoxon signed-rank, paired by seed") != std::string::npos);
  o.test = "bootstrap";
  CHECK(pgbench::compare_results(single(worse), single(ref), o).regression);
  // unpaired (asked for, or other seeds on one side): the spread across repeats hides it
  o.test = "mwu";
  o.paired = false;
  const auto unpaired = pgbench::compare_results(single(worse), single(ref), o);
  CHECK_FALSE(unpaired.regression);
  CHECK(pgbench::format_compare_report(unpaired, o).find("Mann-Whitney U, unpaired") != std::string::npos);
  o.paired = true;
  worse["runs"][0]["seed"] = 7;
  for (const auto& t : pgbench::compare_results(single(worse), single(ref), o).tests) CHECK_FALSE(t.paired);
}
