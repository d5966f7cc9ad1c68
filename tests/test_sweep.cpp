// Sweeps: expansion of sweep files and command-line axes, and the CI-sized sweep of every
// method/updater pair against its committed golden summary (exact: the run is deterministic).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.hpp"
#include "core/json.hpp"
#include "io/gzip.hpp"
#include "sweep/sweep.hpp"
#include "test_support.hpp"

using namespace pgbench;
namespace fs = std::filesystem;
using pgbench::testing::read_text;

namespace {
fs::path temp_dir(const std::string& tag) { return pgbench::testing::fresh_temp_dir("pgbench-sweep-" + tag); }
}  // namespace

TEST_CASE("sweep: axes form a cartesian product in definition order", "[sweep]") {
  std::vector<std::string> plain;
  std::vector<SweepAxis> axes;
  split_sets({"updater.lr=0.1,0.01", "protocol.episodes=100", "init.gains=[1,2,3,4]", "estimator.method=fd,vpg"}, plain,
             axes);
  REQUIRE(plain == std::vector<std::string>{"protocol.episodes=100", "init.gains=[1,2,3,4]"});
  REQUIRE(axes.size() == 2);
  const auto ex = expand_sweep("", "", plain, axes, {});
  REQUIRE(ex.size() == 4);
  CHECK(ex[0].name == "lr=0.1,method=fd");
  CHECK(ex[1].name == "lr=0.1,method=vpg");
  CHECK(ex[2].name == "lr=0.01,method=fd");
  CHECK(ex[3].name == "lr=0.01,method=vpg");
  CHECK(*ex[2].config.updater.lr == 0.01);
  CHECK(ex[3].config.estimator.method == "vpg");
  for (const auto& e : ex) CHECK(e.config.protocol.episodes == 100);
}

TEST_CASE("sweep: sweep files name experiments and reject unknown keys", "[sweep]") {
  const fs::path d = temp_dir("file");
  std::ofstream(d / "base.json") << R"({"protocol": {"repeats": 3}})";
  std::ofstream(d / "s.json") << R"({"base": "base.json", "set": {"protocol.episodes": 50},
    "experiments": [{"name": "a", "set": {"estimator.method": "fd"}}, {"name": "b", "preset": {"updater": {"name": "gd"}}}],
    "axes": {"protocol.seed": [1, 2]}})";
  const auto ex = expand_sweep((d / "s.json").string(), "", {}, {}, {});
  REQUIRE(ex.size() == 4);
  CHECK(ex[0].name == "a,seed=1");
  CHECK(ex[3].name == "b,seed=2");
  CHECK(ex[0].config.protocol.repeats == 3);
  CHECK(ex[0].config.protocol.episodes == 50);
  CHECK(ex[0].config.estimator.method == "fd");
  CHECK(ex[2].config.updater.name == "gd");
  CHECK(ex[3].config.protocol.seed == 2);

  std::ofstream(d / "bad.json") << R"({"experiment": []})";
  CHECK_THROWS_WITH(expand_sweep((d / "bad.json").string(), "", {}, {}, {}),
                    Catch::Contains("/experiment") && Catch::Contains("did you mean \"experiments\""));
  std::ofstream(d / "bad2.json") << R"({"experiments": [{"name": "x", "set": {"plant.dt": -1}}]})";
  CHECK_THROWS_WITH(expand_sweep((d / "bad2.json").string(), "", {}, {}, {}),
                    Catch::Contains("experiment x") && Catch::Contains("/plant/dt"));
  std::ofstream(d / "dup.json") << R"({"experiments": [{"name": "x"}, {"name": "x"}]})";
  CHECK_THROWS_AS(expand_sweep((d / "dup.json").string(), "", {}, {}, {}), ConfigError);
  fs::remove_all(d);
}

TEST_CASE("sweep: the CI sweep of every method/updater pair matches its golden summary", "[sweep][golden]") {
  const fs::path d = temp_dir("golden");
  const std::string cmd = std::string(PGBENCH_EXE) + " -q sweep " + PGBENCH_PRESETS_DIR + "/ci-sweep.json -o " +
                          d.string() + " --threads 2";
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  const std::string got = read_text(d / "summary.csv");
  const std::string want = read_text(fs::path(PGBENCH_TESTS_DIR) / "golden" / "ci-sweep-summary.csv");
  // a deliberate change of results regenerates the golden file:
  //   pgbench -q sweep presets/ci-sweep.json -o /tmp/ci && cp /tmp/ci/summary.csv tests/golden/ci-sweep-summary.csv
  CHECK(got == want);
  for (const char* f : {"index.json", "summary.md", "fd-gd.json", "vpg-irprop-plus.json", "fd-noisy.json"})
    CHECK(fs::exists(d / f));
  fs::remove_all(d);
}

TEST_CASE("sweep: report writes Markdown and figure data, with a note in place of figures without gnuplot",
          "[sweep][report]") {
  const fs::path d = temp_dir("report");
  const std::string exe = std::string(PGBENCH_EXE);
  // two of the paper's experiments, cut short, and one of the user's own
  std::ofstream(d / "s.json") << R"({"set": {"protocol.repeats": 2, "protocol.episodes": 200},
    "experiments": [{"name": "table3-enac-gd-0.01", "set": {"estimator.method": "enac", "updater.name": "gd"}},
                    {"name": "figure5-enac-gd-unbounded", "set": {"estimator.method": "enac", "updater.name": "gd",
                                                                  "plant.clip_force": false}},
                    {"name": "mine", "description": "my own's VPG_Rprop", "set": {"estimator.method": "vpg"}}]})";
  const std::string sweep = exe + " -q sweep " + (d / "s.json").string() + " -o " + (d / "runs").string();
  REQUIRE(std::system(sweep.c_str()) == 0);
  const std::string report_base = exe + " -q report " + (d / "runs").string() + " --paper " + PGBENCH_SOURCE_DIR +
                                  "/docs/paper-numbers.json --figures " + (d / "fig").string() + " --no-gnuplot";
  const std::string report = report_base + " -o " + (d / "r.md").string();
  REQUIRE(std::system(report.c_str()) == 0);
  const std::string md = read_text(d / "r.md");
  // the paper's tables and figures that have a row or curve here, and only those
  CHECK(md.find("## Table III") != std::string::npos);
  CHECK(md.find("## Table I: finite differences (FD)") == std::string::npos);
  CHECK(md.find("not run") == std::string::npos);
  CHECK(md.find("full run") == std::string::npos);  // 2 of the paper's experiments are not a full run
  CHECK(md.find(", 2 of them among the paper's") != std::string::npos);
  CHECK(md.find("*Figure not rendered: gnuplot is not installed") != std::string::npos);
  CHECK(fs::exists(d / "fig" / "figure5.dat"));
  CHECK(fs::exists(d / "fig" / "figure5.gp"));
  CHECK_FALSE(fs::exists(d / "fig" / "figure5.svg"));
  CHECK(md.find("## The paper's findings, checked") != std::string::npos);
  CHECK(md.find("Ours: -inf") == std::string::npos);  // a finding that did not run quotes no numbers
  // the user's experiment: its row in the sweep's other experiments, and its curve, titled by
  // its description (quoted for gnuplot, no enhanced-text markup)
  CHECK(md.find("## The sweep's other experiments") != std::string::npos);
  CHECK(md.find("| my own's VPG_Rprop `mine` | vpg-rprop | 2 x 200 |") != std::string::npos);
  const std::string gp = read_text(d / "fig" / "sweep-curves.gp");
  CHECK(gp.find("title 'my own''s VPG_Rprop'") != std::string::npos);
  CHECK(gp.find("noenhanced") != std::string::npos);
  CHECK(gp.find("#0072B2") != std::string::npos);
  // a missing notes file is an I/O error and leaves no report behind
  const std::string bad = report_base + " --notes " + (d / "missing.md").string() + " -o " + (d / "r2.md").string();
  const int status = std::system(bad.c_str());
  CHECK(WEXITSTATUS(status) == 66);
  CHECK_FALSE(fs::exists(d / "r2.md"));
  fs::remove_all(d);
}

TEST_CASE("sweep: report of any sweep goes next to it, with the paper's numbers compiled in", "[sweep][report]") {
  const fs::path d = temp_dir("report-any");
  // run from a folder that holds no docs/: the paper's numbers are in the binary
  const std::string in_d = "cd " + d.string() + " && " + std::string(PGBENCH_EXE);
  const std::string sweep = in_d + " -q sweep --preset " + PGBENCH_PRESETS_DIR +
                            "/quick.json --seeds 2 --episodes 100 --set plant.noise_level=0,0.05 -o runs";
  REQUIRE(std::system(sweep.c_str()) == 0);
  REQUIRE(std::system((in_d + " -q report runs --no-gnuplot").c_str()) == 0);
  const std::string md = read_text(d / "runs" / "report.md");
  CHECK(md.find("# Report of a sweep") != std::string::npos);
  CHECK(md.find("## Table") == std::string::npos);
  CHECK(md.find("findings") == std::string::npos);
  CHECK(md.find("## Experiments") != std::string::npos);
  CHECK(md.find("`noise_level=0.05` | vpg-rprop | 2 x 100 |") != std::string::npos);
  CHECK(md.find("figures/sweep-curves.dat") != std::string::npos);
  CHECK(fs::exists(d / "runs" / "figures" / "sweep-curves.gp"));
  CHECK_FALSE(fs::exists(d / "docs"));
  fs::remove_all(d);
}

TEST_CASE("sweep: report of one train result writes its page beside it, with its table and learning curve",
          "[sweep][report]") {
  const fs::path d = temp_dir("report-train");
  const std::string in_d = "cd " + d.string() + " && " + std::string(PGBENCH_EXE);
  REQUIRE(std::system(
              (in_d + " -q train --preset " + PGBENCH_PRESETS_DIR + "/quick.json --episodes 200 -o q.json").c_str()) ==
          0);
  REQUIRE(std::system((in_d + " -q report q.json --no-gnuplot").c_str()) == 0);
  const std::string md = read_text(d / "q-report.md");
  CHECK_THAT(md, Catch::Contains("# Report of a train result") &&
                     Catch::Contains("from the train result `q.json` (2 repeats x 200 episodes)") &&
                     Catch::Contains("The run that wrote it took ") &&
                     Catch::Contains("| `q` | vpg-rprop | 2 x 200 |") && Catch::Contains("figures/q-curves.dat") &&
                     !Catch::Contains("## Table"));
  CHECK(fs::exists(d / "figures" / "q-curves.gp"));
  // --beyond compares a sweep's methods: not for one run
  CHECK(WEXITSTATUS(std::system((in_d + " -q report q.json --beyond 2>/dev/null").c_str())) == 2);
  fs::remove_all(d);
}

TEST_CASE("sweep: report's figure scripts rerun from their own folder, and without gnuplot it says so once",
          "[sweep][report]") {
  const fs::path d = temp_dir("report-gnuplot");
  const std::string in_d = "cd " + d.string() + " && " + std::string(PGBENCH_EXE);
  REQUIRE(std::system((in_d + " -q sweep " + PGBENCH_PRESETS_DIR + "/ci-sweep.json -o s").c_str()) == 0);
  // no gnuplot on the PATH: one warning for the whole report, the tables, data and scripts written
  REQUIRE(std::system(
              ("cd " + d.string() + " && PATH=/nonexistent " + PGBENCH_EXE + " report s 2>no-gnuplot.log").c_str()) ==
          0);
  const std::string log = read_text(d / "no-gnuplot.log");
  CHECK(log.find("gnuplot is not installed") != std::string::npos);
  CHECK(log.find("gnuplot is not installed") == log.rfind("gnuplot is not installed"));
  CHECK(read_text(d / "s" / "report.md").find("## Experiments") != std::string::npos);
  // every script names its SVG and its data without a folder
  const std::regex quoted(R"('([^']*\.(svg|dat))')");
  std::vector<fs::path> scripts;
  for (const auto& e : fs::directory_iterator(d / "s" / "figures"))
    if (e.path().extension() == ".gp") scripts.push_back(e.path());
  REQUIRE(scripts.size() >= 2);
  for (const auto& gp : scripts) {
    INFO(gp.string());
    const std::string text = read_text(gp);
    std::size_t named = 0;
    for (std::sregex_iterator it(text.begin(), text.end(), quoted), end; it != end; ++it, ++named)
      CHECK((*it)[1].str().find('/') == std::string::npos);
    CHECK(named >= 2);
    CHECK(fs::exists(fs::path(gp).replace_extension(".dat")));
    CHECK_FALSE(fs::exists(fs::path(gp).replace_extension(".svg")));  // not drawn without gnuplot
  }
  // where gnuplot is installed, each script redraws its SVG from inside the folder
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0)
    for (const auto& gp : scripts) {
      INFO(gp.string());
      const fs::path svg = fs::path(gp).replace_extension(".svg");
      CHECK(std::system(("cd " + gp.parent_path().string() + " && gnuplot " + gp.filename().string() + " 2>/dev/null")
                            .c_str()) == 0);
      CHECK(fs::exists(svg));
    }
  fs::remove_all(d);
}

TEST_CASE("sweep: report --beyond tables every method per task, with the tuning rule's pick", "[sweep][report]") {
  const fs::path d = temp_dir("beyond");
  const std::string exe = std::string(PGBENCH_EXE);
  // two methods on two tasks, and a tuning sweep of one of them over two values
  std::ofstream(d / "s.json") << R"({"set": {"protocol.repeats": 4, "protocol.episodes": 200},
    "experiments": [{"name": "vpg-rprop", "set": {"estimator.method": "vpg", "updater.name": "rprop"}},
                    {"name": "vpg-rprop-noisy", "set": {"estimator.method": "vpg", "plant.noise_level": 0.05}},
                    {"name": "pgpe", "set": {"estimator.method": "pgpe", "estimator.pgpe.alpha_mu": 0.8}},
                    {"name": "pgpe-noisy", "set": {"estimator.method": "pgpe", "estimator.pgpe.alpha_mu": 0.8,
                                                   "plant.noise_level": 0.05}}]})";
  std::ofstream(d / "t.json") << R"({"set": {"protocol.repeats": 4, "protocol.episodes": 200, "protocol.seed": 7},
    "experiments": [{"name": "pgpe-0.01", "set": {"estimator.method": "pgpe", "estimator.pgpe.alpha_mu": 0.01}},
                    {"name": "pgpe-0.8", "set": {"estimator.method": "pgpe", "estimator.pgpe.alpha_mu": 0.8}}]})";
  for (const char* s : {"s", "t"}) {
    const std::string sweep = exe + " -q sweep " + (d / (std::string(s) + ".json")).string() + " -o " +
                              (d / (std::string(s) + "-runs")).string();
    REQUIRE(std::system(sweep.c_str()) == 0);
  }
  const std::string report = exe + " -q report " + (d / "s-runs").string() + " --beyond --tuning " +
                             (d / "t-runs").string() + " --no-gnuplot --figures " + (d / "fig").string() + " -o " +
                             (d / "b.md").string();
  // without the tasks' optima: the tables, and no score to pool
  REQUIRE(std::system(report.c_str()) == 0);
  CHECK(read_text(d / "b.md").find("without one there is no aggregate") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "fig" / "beyond-profile.dat"));
  // the best linear controller of each repeat's test set, on both tasks
  for (const char* noise : {"0", "0.05"}) {
    const std::string opt = exe + " -q optimum --restarts 1 --evaluations 40 --set protocol.repeats=4 --set " +
                            "plant.noise_level=" + noise + " -o " + (d / ("o" + std::string(noise) + ".json")).string();
    REQUIRE(std::system(opt.c_str()) == 0);
  }
  REQUIRE(std::system((report + " --optimum " + (d / "o0.json").string() + " --optimum " + (d / "o0.05.json").string())
                          .c_str()) == 0);
  const std::string md = read_text(d / "b.md");
  for (const char* s :
       {"## Aggregates over both tasks", "## The noise-free plant", "## The noisy plant (noise level 0.05)",
        "| pgpe (`pgpe`) | estimator.pgpe.alpha_mu = 0.8 |", "| pgpe (`pgpe-noisy`) |",
        "| vpg-rprop (`vpg-rprop`) | defaults |", "**pgpe**, `estimator.pgpe.alpha_mu`:", "## Performance profile",
        "tuned on a log grid of two values"}) {
    INFO(s);
    CHECK(md.find(s) != std::string::npos);
  }
  // per-task tables first, the pooled aggregates after the distance from the optimum
  CHECK(md.find("## The noise-free plant") < md.find("## Distance from the best linear controller"));
  CHECK(md.find("## Distance from the best linear controller") < md.find("## Aggregates over both tasks"));
  // the pooled IQM score of pgpe by hand: s = (R - R0)/(R* - R0) per repeat, R0 the first test, R
  // the last, R* the optimum file's best for the repeat; the middle 4 of the 8 pooled values
  std::vector<double> s;
  for (const char* task : {"", "-noisy"}) {
    const auto result = Json::parse(read_text(d / "s-runs" / ("pgpe" + std::string(task) + ".json")));
    const auto optimum = Json::parse(read_text(d / (std::string("o") + (*task ? "0.05" : "0") + ".json")));
    for (const auto& run : result.at("runs")) {
      const auto c = run.at("curve").at("cost").get<std::vector<double>>();
      const double best = optimum.at("runs").at(run.at("repeat").get<std::size_t>()).at("cost").get<double>();
      s.push_back((c.back() - c.front()) / (best - c.front()));
    }
  }
  REQUIRE(s.size() == 8);
  std::sort(s.begin(), s.end());
  char iqm[32];
  std::snprintf(iqm, sizeof iqm, "| pgpe | %.3f |", (s[2] + s[3] + s[4] + s[5]) / 4.0);
  INFO(md);
  CHECK(md.find(iqm) != std::string::npos);
  // 200 episodes: alpha_mu 0.8 learns, 0.01 barely moves, so the rule picks 0.8, which is reported
  CHECK(md.find("**0.8 → ") != std::string::npos);
  CHECK(md.find("(reported at the pick)") != std::string::npos);
  CHECK(fs::exists(d / "fig" / "beyond-profile.dat"));
  CHECK(fs::exists(d / "fig" / "beyond-curves-noisy.gp"));
  fs::remove_all(d);
}

TEST_CASE("sweep: Python's gzip, csv and float() read curves.csv.gz back to the result files' costs, exactly",
          "[sweep]") {
  // two noise levels and two learning rates, one of them far too large
  const fs::path d = temp_dir("curves-python");
  const std::string cmd = std::string(PGBENCH_EXE) + " -q sweep --preset " + PGBENCH_PRESETS_DIR +
                          "/quick.json --seeds 3 --episodes 200 --set plant.noise_level=0,0.05 "
                          "--set updater.name=gd --set updater.lr=0.01,10 -o " +
                          d.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string check = "/usr/bin/python3 " + std::string(PGBENCH_SOURCE_DIR) + "/scripts/check-curves.py ";
  const auto ok = pgbench::testing::run_shell(check + d.string(), d);
  INFO(ok.err);
  CHECK(ok.code == 0);
  // one cost edited in a result file: the check must see it
  const fs::path f = d / "noise_level=0.05,lr=10.json";
  std::string text = read_text(f);
  const std::size_t at = text.find("\"cost\": [");
  REQUIRE(at != std::string::npos);
  const std::size_t digit = text.find_first_of("123456789", at);
  text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
  std::ofstream(f, std::ios::binary) << text;
  const auto bad = pgbench::testing::run_shell(check + d.string(), d);
  CHECK(bad.code == 1);
  CHECK(bad.err.find("the result file has") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("sweep: summary.csv has a column per swept key and curves.csv.gz every curve in long format", "[sweep]") {
  const fs::path d = temp_dir("csv");
  const std::string cmd = std::string(PGBENCH_EXE) + " -q sweep --preset " + PGBENCH_PRESETS_DIR +
                          "/quick.json --seeds 2 --episodes 100 --set plant.noise_level=0,0.05 -o " + d.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string summary = read_text(d / "summary.csv");
  const auto lines = [](const std::string& s) {
    std::vector<std::string> v;
    std::size_t a = 0;
    for (std::size_t b; (b = s.find('\n', a)) != std::string::npos; a = b + 1) v.push_back(s.substr(a, b - a));
    return v;
  };
  const auto sl = lines(summary);
  REQUIRE(sl.size() == 3);
  // the one swept key is a column of its own; the levels keep their sign
  CHECK(sl[0].rfind("experiment,method,updater,plant.noise_level,lr,repeats,episodes,initial,episodes_to_-120,"
                    "episodes_to_-80,",
                    0) == 0);
  CHECK(sl[1].find(",vpg,rprop,0.0,") != std::string::npos);
  CHECK(sl[2].find(",vpg,rprop,0.05,") != std::string::npos);
  // curves.csv.gz: 2 experiments x 2 repeats x 3 evaluation points (0, 50, 100)
  const auto cl = lines(gunzip(read_text(d / "curves.csv.gz"), "curves.csv.gz"));
  CHECK(cl[0] == "experiment,method,updater,plant.noise_level,repeat,seed,episode,cost,status");
  REQUIRE(cl.size() == 1 + 2 * 2 * 3);
  CHECK(cl[12].find(",vpg,rprop,0.05,1,") != std::string::npos);
  CHECK(cl[12].find(",100,") != std::string::npos);
  fs::remove_all(d);
}
