// io readers: every file pgbench reads back (results, job files, a sweep's index, optimum
// results, the paper's numbers) is checked field by field against its schema and the dimensions
// of the config it echoes; a tampered file is refused with exit 65, naming the file and the JSON
// pointer, never read past its end, padded, defaulted or turned into an internal error.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "config/load.hpp"
#include "core/error.hpp"
#include "core/file_kind.hpp"
#include "io/jobfile.hpp"
#include "io/result_file.hpp"
#include "io/sweep_index.hpp"
#include "methods/cma_es_method.hpp"
#include "registry/registry.hpp"
#include "test_support.hpp"

using namespace pgbench;
namespace fs = std::filesystem;
using pgbench::testing::fresh_temp_dir;
using pgbench::testing::read_text;

namespace {
std::string exe() { return std::string(PGBENCH_EXE); }
std::string presets() { return std::string(PGBENCH_PRESETS_DIR); }

using Ran = pgbench::testing::ShellRun;
Ran run(const std::string& cmd, const fs::path& dir) { return pgbench::testing::run_shell(cmd, dir); }

Json load(const fs::path& p) { return Json::parse(read_text(p)); }
void save(const fs::path& p, const Json& j) { std::ofstream(p) << j.dump(1); }

// a refusal as the issue asks: exit 65, the file and the pointer named, no library text
void check_refused(const Ran& r, const std::string& file, const std::string& pointer) {
  INFO(r.err);
  CHECK(r.code == 65);
  CHECK_THAT(r.err, Catch::Contains(file) && Catch::Contains(pointer));
  CHECK_THAT(r.err, !Catch::Contains("json.exception") && !Catch::Contains("internal error"));
}
// A result as an earlier version wrote it: "format" where the envelope is, no summary.final and
// .diverged (`format` empty: a file from before the format field).
Json legacy_result(Json j, const std::string& format) {
  j.erase("kind");
  j.erase("schema_version");
  j["summary"].erase("final");
  j["summary"].erase("diverged");
  if (format.empty()) return j;
  Json out = Json::object();
  out["format"] = format;
  for (auto it = j.begin(); it != j.end(); ++it) out[it.key()] = it.value();
  return out;
}
}  // namespace

TEST_CASE("readers: --from refuses a tampered final_offset instead of reading past it or padding it", "[readers]") {
  const fs::path d = fresh_temp_dir("pgbench-readers-offset");
  REQUIRE(run(exe() + " -q train --preset " + presets() +
                  "/lqr/dean.json --method ars-v2 --seeds 2 --episodes 400 -o " + (d / "ars.json").string(),
              d)
              .code == 0);
  const Json good = load(d / "ars.json");
  REQUIRE(good.at("kind") == "train");
  REQUIRE(good.at("schema_version") == schema_of(FileKind::kResult).version);
  REQUIRE(good.at("runs").at(0).at("final_offset").size() == 3);
  CHECK(run(exe() + " evaluate --from " + (d / "ars.json").string() + " --episodes 3", d).code == 0);
  for (const Json& offset : {Json{1, 2, 3, 4, 5}, Json(std::vector<double>(100, 1.0)), Json{1}, Json::array()}) {
    Json j = good;
    j["runs"][0]["final_offset"] = offset;
    save(d / "x.json", j);
    for (const char* cmd : {"evaluate --episodes 3", "simulate"})
      check_refused(run(exe() + " " + cmd + " --from " + (d / "x.json").string(), d), "x.json", "/runs/0/final_offset");
  }
  Json j = good;
  j["runs"][0].erase("final_offset");  // ARS V2's controller is affine: no offset is another controller
  save(d / "x.json", j);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json", "/runs/0/final_offset");
  fs::remove_all(d);
}

TEST_CASE("readers: --from evaluates with the config a result was learned with, or refuses it", "[readers]") {
  const fs::path d = fresh_temp_dir("pgbench-readers-from");
  REQUIRE(run(exe() + " -q train --preset " + presets() + "/quick.json --episodes 100 -o " + (d / "r.json").string(), d)
              .code == 0);
  const Json good = load(d / "r.json");
  const auto refused = [&](const Json& j, const std::string& pointer) {
    save(d / "x.json", j);
    check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json", pointer);
  };
  Json j = good;
  j["config"].erase("protocol");  // would be tested on 500 steps instead of the run's own
  refused(j, "/config/protocol/");
  j = good;
  j["config"]["protocol"]["test_steps"] = 200;  // an edited echo: the summary was not made with it
  j["config"]["plant"]["bogus"] = 1;
  refused(j, "/config");
  j = good;
  j["runs"][0].erase("final");
  refused(j, "/runs/0/final");
  j = good;
  j["runs"][1]["final"]["gains"] = {1.0, 2.0};
  refused(j, "/runs/1/final/gains");
  j = good;
  j["format"] = "pgbench-result/2";  // an envelope and a format: which one is it?
  refused(j, "/format");
  j = legacy_result(good, "pgbench-result/9");
  refused(j, "/format");
  j = good;
  j["schema_version"] = 99;  // a file of a later pgbench
  refused(j, "/schema_version");
  j = good;
  j["kind"] = "simulate";
  refused(j, "/kind");
  j["kind"] = "optimum";  // a kind with a reader of its own is named
  refused(j, "/: a result of pgbench optimum, not a train result");
  j = good;
  j["summary"]["final"] = -1.0;  // the summary restates the curve and the runs
  refused(j, "/summary/final");
  j = good;
  j["summary"]["diverged"] = 1;
  refused(j, "/summary/diverged");
  j = legacy_result(good, "pgbench-result/2");  // version 2 had neither
  j["summary"]["final"] = good.at("summary").at("final");
  refused(j, "/summary/final");
  j = good;
  j["runs"][0]["curve"]["cost"].push_back(-100.0);
  refused(j, "/runs/0/curve/cost");
  j = good;
  j["runs"][0]["seed"] = 7;
  refused(j, "/runs/0");
  j = good;
  j["summary"]["best"] = "good";
  refused(j, "/summary/best");
  // the same file as version 2 wrote it, and without the format field (before it existed): read
  save(d / "v2.json", legacy_result(good, "pgbench-result/2"));
  CHECK(run(exe() + " evaluate --from " + (d / "v2.json").string(), d).code == 0);
  save(d / "old.json", legacy_result(good, ""));
  CHECK(run(exe() + " evaluate --from " + (d / "old.json").string(), d).code == 0);
  fs::remove_all(d);
}

TEST_CASE("readers: a result's echo holds what ran, or (version 1) what ran beside other sections of its time",
          "[readers]") {
  const fs::path d = fresh_temp_dir("pgbench-readers-echo");
  REQUIRE(run(exe() + " -q train --preset " + presets() + "/quick.json --episodes 100 -o " + (d / "r.json").string(), d)
              .code == 0);
  const Json good = load(d / "r.json");
  Config cfg;
  apply_json(good.at("config"), cfg, "r.json");
  resolve(cfg);
  REQUIRE(good.at("config") == echo_json(cfg));
  CHECK_FALSE(good.at("config").at("estimator").contains("cmaes"));
  // version 1 echoed the whole tree: still read
  Json j = legacy_result(good, "pgbench-result/1");
  j["config"] = to_json(cfg);
  save(d / "v1.json", j);
  CHECK(run(exe() + " evaluate --from " + (d / "v1.json").string() + " --episodes 3", d).code == 0);
  // a section of a component that did not run, beside what ran: neither
  j = good;
  j["config"]["estimator"]["cmaes"] = to_json(cfg).at("estimator").at("cmaes");
  save(d / "x.json", j);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json", "/config/estimator/cmaes");
  // this version's format with every section: refused
  j = good;
  j["config"] = to_json(cfg);
  save(d / "x.json", j);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json", "/config/");
  // version 1 written before a component existed (its section absent): read
  j = legacy_result(good, "pgbench-result/1");
  j["config"] = to_json(cfg);
  j["config"]["updater"].erase("adam");
  save(d / "v1-older.json", j);
  CHECK(run(exe() + " evaluate --from " + (d / "v1-older.json").string() + " --episodes 3", d).code == 0);
  // version 1 with a setting of what ran missing: refused
  j["config"]["updater"]["rprop"].erase("eta_plus");
  save(d / "x.json", j);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json", "/config/updater/rprop");
  fs::remove_all(d);
}

TEST_CASE("readers: a summary's levels are the plant's, an absolute level's text, or refused", "[readers]") {
  const fs::path d = fresh_temp_dir("pgbench-readers-levels");
  REQUIRE(run(exe() + " -q train --preset " + presets() + "/lqr/dean.json --episodes 200 --seeds 2 -o " +
                  (d / "r.json").string(),
              d)
              .code == 0);
  const Json good = load(d / "r.json");
  CHECK(good.at("summary").at("episodes_to").contains("gap_0.1"));
  const ResultFile f = read_result_file((d / "r.json").string());
  REQUIRE(f.summary.curve.reached.size() == 2);
  CHECK(f.summary.curve.reached[0].name == "gap_0.1");
  CHECK(f.summary.curve.reached[0].value == Approx(-1.1 * 11.5744).epsilon(1e-5));
  // an LQR file of an earlier version gave the cart-pole's levels: absolute levels, read
  Json j = good;
  j["summary"]["episodes_to"] = Json{{"-120", 0}, {"-80", nullptr}};
  save(d / "old.json", j);
  const ResultFile old = read_result_file((d / "old.json").string());
  REQUIRE(old.summary.curve.reached.size() == 2);
  CHECK(old.summary.curve.reached[1].value == -80.0);
  // a name that is neither the plant's nor a number, or not a name at all
  j["summary"]["episodes_to"] = Json{{"gap_0.5", nullptr}};
  save(d / "x.json", j);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json",
                "/summary/episodes_to/gap_0.5");
  j["summary"]["episodes_to"] = Json{{"a,b", nullptr}};
  save(d / "x.json", j);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json", "/summary/episodes_to/");
  fs::remove_all(d);
}

TEST_CASE("readers: an LQR echo holds the LQR's initial controllers, or (an earlier version) the cart-pole's unread",
          "[readers]") {
  const fs::path d = fresh_temp_dir("pgbench-readers-init");
  REQUIRE(run(exe() + " -q train --preset " + presets() + "/lqr/dean.json --episodes 200 --seeds 2 -o " +
                  (d / "r.json").string(),
              d)
              .code == 0);
  const Json good = load(d / "r.json");
  // the LQR's own: the zero gain, and no vector (none has a default of the LQR's shape)
  CHECK(good.at("config").at("init") == Json{{"kind", "zero"}});
  // an earlier version echoed the cart-pole's default vectors for every plant; unread by init.kind=zero: read
  const Json legacy = {{"low", {-50.0, -50.0, -50.0, -50.0}},
                       {"high", {50.0, 50.0, 50.0, 50.0}},
                       {"gains", {30.61, 7.77, 0.45, 1.72}},
                       {"stab_low", {5.0, 0.5, 0.5, 0.5}},
                       {"stab_high", {45.0, 10.0, 4.0, 8.0}}};
  Json j = good;
  for (const auto& [k, v] : legacy.items()) j["config"]["init"][k] = v;
  save(d / "old.json", j);
  const ResultFile old = read_result_file((d / "old.json").string());
  CHECK(old.config.init.kind == "zero");
  CHECK(old.config.init.low.empty());
  CHECK(
      run(exe() + " compare " + (d / "r.json").string() + " " + (d / "old.json").string() + " --mode exact", d).code ==
      0);
  // any other vector of the wrong shape is refused, read or not
  j = good;
  j["config"]["init"]["low"] = {-50.0, -50.0, -50.0, -49.0};
  save(d / "x.json", j);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json", "/init/low");
  j = good;
  j["config"]["init"]["kind"] = "fixed";
  j["config"]["init"]["gains"] = legacy.at("gains");
  save(d / "x.json", j);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json", "/init/gains");
  fs::remove_all(d);
}

TEST_CASE("readers: echoes of earlier versions: CMA-ES ran lambda = its episodes per update, natural is fisher-step",
          "[readers]") {
  // before cmaes.evaluations and cmaes.uncertainty_handling, population 0 meant
  // protocol.episodes_per_update: such an echo is read as what it ran; this version's echo, with
  // population 0 meaning the tutorial's rule, is read as it says
  const fs::path d = fresh_temp_dir("pgbench-readers-cmaes");
  REQUIRE(run(exe() +
                  " -q train --method cmaes --set estimator.cmaes.population=20 --set protocol.episodes_per_update=20" +
                  " --set protocol.eval_every=100" + " --episodes 200 --seeds 2 -o " + (d / "r.json").string(),
              d)
              .code == 0);
  const Json good = load(d / "r.json");
  CHECK(read_result_file((d / "r.json").string()).config.section<CmaEsMethodConfig>("cmaes").population == 20);
  Json j = good;
  j["config"]["estimator"]["cmaes"]["population"] = 0;
  j["config"]["estimator"]["cmaes"].erase("evaluations");
  j["config"]["estimator"]["cmaes"].erase("uncertainty_handling");
  save(d / "old.json", j);
  const ResultFile old = read_result_file((d / "old.json").string());
  CHECK(old.config.section<CmaEsMethodConfig>("cmaes").population == 20);
  CHECK(episodes_per_update(old.config, old.layout) == 20);
  // this version's echo with population 0: lambda 10 (the tutorial's 8, raised to divide 100)
  j = good;
  j["config"]["estimator"]["cmaes"]["population"] = 0;
  save(d / "new.json", j);
  const ResultFile now = read_result_file((d / "new.json").string());
  CHECK(episodes_per_update(now.config, now.layout) == 10);
  // the updater natural of an earlier version is read as fisher-step, its section at the new place
  REQUIRE(
      run(exe() + " -q train --method vpg --update fisher-step --episodes 100 --seeds 2 -o " + (d / "f.json").string(),
          d)
          .code == 0);
  Json fisher = load(d / "f.json");
  fisher["config"]["updater"]["name"] = "natural";
  fisher["config"]["updater"]["natural"] = fisher["config"]["updater"]["fisher_step"];
  fisher["config"]["updater"].erase("fisher_step");
  save(d / "old-natural.json", fisher);
  const ResultFile natural = read_result_file((d / "old-natural.json").string());
  CHECK(natural.config.updater.name == "fisher-step");
  CHECK(
      run(exe() + " compare " + (d / "f.json").string() + " " + (d / "old-natural.json").string() + " --mode exact", d)
          .code == 0);
  // one of the new keys without the other is neither version's echo
  j["config"]["estimator"]["cmaes"].erase("evaluations");
  save(d / "x.json", j);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json",
                "/config/estimator/cmaes/evaluations");
  fs::remove_all(d);
}

TEST_CASE("readers: every golden result file and index reads back through the checked readers", "[readers]") {
  const fs::path g = fs::path(PGBENCH_TESTS_DIR) / "golden" / "ci-sweep";
  const SweepIndex ix = read_sweep_index(g);
  REQUIRE(!ix.experiments.empty());
  for (const auto& e : ix.experiments) {
    const ResultFile f = read_result_file((g / e.file).string());
    CHECK(f.runs.size() == static_cast<std::size_t>(f.config.protocol.repeats));
    for (const auto& r : f.runs) {
      CHECK(static_cast<std::size_t>(r.run.final_params.size()) == f.layout.size());
      CHECK(r.run.eval_costs.size() == f.curve.size());
    }
  }
}

TEST_CASE("readers: report and compare refuse bad result files and indexes with 65 and the pointer", "[readers]") {
  const fs::path d = fresh_temp_dir("pgbench-readers-report");
  const fs::path s = d / "s";
  REQUIRE(run(exe() + " -q sweep --preset " + presets() +
                  "/quick.json --seeds 2 --episodes 100 --set estimator.method=vpg,fd -o " + s.string(),
              d)
              .code == 0);
  const std::string exp = "method=vpg.json";
  const Json good = load(s / exp);
  const Json index = load(s / "index.json");
  const auto refused = [&](const std::string& file, const Json& j, const std::string& pointer) {
    const fs::path t = d / "t";
    fs::remove_all(t);
    fs::create_directories(t);
    for (const auto& f : fs::directory_iterator(s))
      if (f.is_regular_file() && f.path().filename().string()[0] != '.')
        fs::copy_file(f.path(), t / f.path().filename());
    save(t / file, j);
    check_refused(run(exe() + " report " + t.string() + " --no-gnuplot -o " + (d / "r.md").string(), d), file, pointer);
    const Ran c = run(exe() + " compare " + t.string() + " " + s.string(), d);
    INFO(c.err);
    CHECK(c.code == 2);  // compare: every input problem is 2
    CHECK_THAT(c.err, Catch::Contains(pointer) && !Catch::Contains("json.exception"));
  };
  Json j = good;
  j["summary"]["best"] = nullptr;
  refused(exp, j, "/summary/best");
  j["summary"]["best"] = "x";
  refused(exp, j, "/summary/best");
  j = good;
  j.erase("summary");
  refused(exp, j, "/summary");
  j = good;
  j["curve"].push_back(j["curve"].back());
  refused(exp, j, "/curve");
  Json ix = index;
  ix["experiments"][0]["file"] = "index.json";  // the index pointing at itself
  refused("index.json", ix, "/experiments/0/file");
  ix = index;
  ix["experiments"][0]["file"] = "../s/method=vpg.json";
  refused("index.json", ix, "/experiments/0/file");
  ix = index;
  ix["experiments"][1]["name"] = ix["experiments"][0]["name"];
  refused("index.json", ix, "/experiments/1/name");
  ix = index;
  ix["context"].erase("date");
  refused("index.json", ix, "/context/date");
  fs::remove_all(d);
}

TEST_CASE("readers: report --paper and --optimum refuse files of another kind with 65, not 66 or 70", "[readers]") {
  const fs::path d = fresh_temp_dir("pgbench-readers-paper");
  const fs::path s = d / "s";
  REQUIRE(run(exe() + " -q sweep --preset " + presets() + "/quick.json --seeds 2 --episodes 100 -o " + s.string(), d)
              .code == 0);
  save(d / "g.json", Json{{"x", 1}});
  check_refused(run(exe() + " report " + s.string() + " --no-gnuplot --paper " + (d / "g.json").string(), d), "g.json",
                "/x");
  Json paper = Json::parse(read_text(fs::path(PGBENCH_SOURCE_DIR) / "docs" / "paper-numbers.json"));
  paper["tables"][0]["rows"][0]["paper"]["best"] = "high";
  save(d / "g.json", paper);
  check_refused(run(exe() + " report " + s.string() + " --no-gnuplot --paper " + (d / "g.json").string(), d), "g.json",
                "/tables/0/rows/0/paper/best");
  // a train result given as an optimum
  fs::copy_file(s / "run.json", d / "opt.json");
  check_refused(run(exe() + " report " + s.string() + " --no-gnuplot --optimum " + (d / "opt.json").string(), d),
                "opt.json", "not a result of pgbench optimum");
  fs::remove_all(d);
}

TEST_CASE("readers: a job file whose run does not fit its config is never merged or resumed from", "[readers][jobs]") {
  const fs::path d = fresh_temp_dir("pgbench-readers-jobs");
  const std::string base = exe() + " -q sweep --preset " + presets() + "/lqr/dean.json --seeds 2 --episodes 400 -o ";
  REQUIRE(run(base + (d / "ref").string(), d).code == 0);
  REQUIRE(run(base + (d / "s0").string() + " --shard 0/2", d).code == 0);
  REQUIRE(run(base + (d / "s1").string() + " --shard 1/2", d).code == 0);
  const fs::path job = d / "s1" / "jobs" / "run" / "1.json";
  REQUIRE(fs::exists(job));
  const Json good = load(job);
  for (const char* key : {"final", "initial"}) {
    Json j = good;
    j["run"][key] = {1.0, 2.0};  // the LQR has 9 gains
    save(job, j);
    const Ran m =
        run(exe() + " merge " + (d / "s0").string() + " " + (d / "s1").string() + " -o " + (d / "m").string(), d);
    INFO(m.err);
    CHECK(m.code == 65);
    CHECK_THAT(m.err, Catch::Contains("missing   1 run/1") &&
                          Catch::Contains(std::string("does not fit its config: /run/") + key));
    CHECK_FALSE(fs::exists(d / "m"));  // a refused merge leaves no folder behind
  }
  Json j = good;
  j["run"]["eval_episodes"] = {0, 200, 400, 600, 800};
  j["run"]["eval_costs"] = {-1.0, -1.0, -1.0, -1.0, -1.0};
  save(job, j);
  CHECK(
      run(exe() + " merge " + (d / "s0").string() + " " + (d / "s1").string() + " -o " + (d / "m").string(), d).code ==
      65);
  // resuming runs the job again, and the results are the clean run's
  j = good;
  j["run"]["final"] = {1.0, 2.0};
  save(d / "ref" / "jobs" / "run" / "1.json", j);
  const Ran again = run(
      exe() + " sweep --preset " + presets() + "/lqr/dean.json --seeds 2 --episodes 400 -o " + (d / "ref").string(), d);
  INFO(again.err);
  CHECK(again.code == 0);
  CHECK_THAT(again.err, Catch::Contains("job run/1") && Catch::Contains("does not fit its config"));
  CHECK(load(d / "ref" / "jobs" / "run" / "1.json")["run"] == good["run"]);
  fs::remove_all(d);
}

TEST_CASE("readers: every JSON file pgbench writes opens with its kind and schema version, which file_kind reads",
          "[readers]") {
  const fs::path d = fresh_temp_dir("pgbench-readers-envelope");
  const std::string q = "cd " + d.string() + " && " + exe() + " -q ";
  const std::string at = " --gains 30.6,7.77,0.45,1.72";
  for (const std::string& cmd :
       {q + "train --preset " + presets() + "/quick.json --episodes 100 -o r.json",
        q + "sweep " + presets() + "/ci-sweep.json -o s --threads 2",
        q + "optimum --preset " + presets() + "/quick.json --repeats 2 --restarts 1 --evaluations 40 -o o.json",
        q + "evaluate --from r.json --episodes 3 -o e.json", q + "simulate --from r.json --format json -o m.json",
        q + "estimate --method vpg --repeats 2" + at + " -o est.json --dump dump.json",
        q + "compare s " + std::string(PGBENCH_SOURCE_DIR) + "/tests/golden/ci-sweep --json c.json"})
    REQUIRE(run(cmd, d).code == 0);
  const std::vector<std::pair<std::string, FileKind>> files{{"r.json", FileKind::kResult},
                                                            {"s/index.json", FileKind::kSweepIndex},
                                                            {"s/vpg-rprop.json", FileKind::kResult},
                                                            {"s/jobs/sweep.json", FileKind::kJobList},
                                                            {"s/jobs/vpg-rprop/0.json", FileKind::kJobFile},
                                                            {"s/.pgbench-files.json", FileKind::kFileManifest},
                                                            {"o.json", FileKind::kOptimum},
                                                            {"e.json", FileKind::kEvaluate},
                                                            {"m.json", FileKind::kSimulate},
                                                            {"est.json", FileKind::kEstimate},
                                                            {"dump.json", FileKind::kRollouts},
                                                            {"c.json", FileKind::kCompare}};
  std::set<std::string> kinds;
  for (const auto& [file, kind] : files) {
    INFO(file);
    const Json j = load(d / file);
    const Schema s = schema_of(kind);
    REQUIRE(s.kind != nullptr);
    kinds.insert(s.kind);
    // the first two keys, so that `head -3` tells what a file is
    REQUIRE(j.size() >= 2);
    CHECK(j.begin().key() == "kind");
    CHECK(j.at("kind") == s.kind);
    CHECK(std::next(j.begin()).key() == "schema_version");
    CHECK(j.at("schema_version") == s.version);
    CHECK_FALSE(j.contains("format"));
    CHECK(file_kind(j) == kind);
  }
  CHECK(kinds.size() == files.size() - 1);  // two result files, one kind
  // the train summary restates the curve's last mean and the diverged repeats
  const Json r = load(d / "r.json");
  CHECK(r.at("summary").at("final") == r.at("curve").back().at("mean"));
  CHECK(r.at("summary").at("diverged") == 0);
  CHECK(load(d / "s/index.json").at("experiments").at(0).at("summary").contains("final"));
  // a result compares exactly with itself as version 2 wrote it: the envelope and the two keys
  // that restate the curve and the runs are no difference
  save(d / "r-v2.json", legacy_result(r, "pgbench-result/2"));
  CHECK(run(exe() + " -q compare " + (d / "r.json").string() + " " + (d / "r-v2.json").string() + " --mode exact", d)
            .code == 0);
  // an envelope of a version that had none is not one this build wrote
  Json old = r;
  old["schema_version"] = 2;
  save(d / "x.json", old);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json", "/schema_version");
  // and the readers refuse one kind read as another, naming /kind
  Json x = r;
  x["kind"] = "evaluate";
  save(d / "x.json", x);
  check_refused(run(exe() + " evaluate --from " + (d / "x.json").string(), d), "x.json", "/kind");
  fs::remove_all(d);
}
