// pgbench compare NEW REFERENCE: regression checks of result files (single runs or sweeps).
// Exit codes (docs/cli.md): 0 no regression, 1 regression, 2 usage or input error -- every
// input problem maps to 2 here, so that a CI job tells "worse" from "could not compare".
#include "compare/compare.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "cli/common.hpp"
#include "core/error.hpp"

namespace pgbench::cli {
namespace {

struct CompareCommand {
  std::string new_path, ref_path, json_out;
  CompareOptions o;
};

void check_options(const CompareOptions& o) {
  if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance)) throw UsageError("--tolerance: must be finite and >= 0");
  if (!(o.alpha > 0.0 && o.alpha < 1.0)) throw UsageError("--alpha: must lie in (0, 1)");
  if (!(o.min_effect >= 0.0) || !std::isfinite(o.min_effect)) throw UsageError("--min-effect: must be finite and >= 0");
  if (o.resamples < 100 || o.resamples > 10000000) throw UsageError("--resamples: must lie in [100, 10000000]");
  for (const auto& m : o.metrics) {
    if (m == "best" || m == "final" || m == "levels") continue;
    // to_NAME: NAME a level's name or a test return; whether the plant has it is checked per experiment
    if (m.rfind("to_", 0) == 0 && pgbench::level_name_problem(m.substr(3)).empty()) continue;
    throw UsageError("--metric: unknown metric \"" + m + "\" (best, final, levels or to_NAME such as to_-120)");
  }
}

void run_compare(CompareCommand& c) {
  check_options(c.o);
  CompareReport report;
  try {
    const ResultSet news = load_results(c.new_path);
    const ResultSet refs = load_results(c.ref_path);
    if (!c.json_out.empty()) check_writable(c.json_out);
    report = compare_results(news, refs, c.o);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  } catch (const InputError& e) {
    throw UsageError(e.what());
  } catch (const OutputError& e) {
    throw UsageError(e.what());
  }
  for (const auto& w : report.warnings) spdlog::warn("compare: {}", w);
  std::cout << format_compare_report(report, c.o);
  std::cout.flush();
  try {
    if (!c.json_out.empty()) write_output(c.json_out, dump_json(compare_report_json(report, c.o)));
  } catch (const OutputError& e) {
    throw UsageError(e.what());
  }
  if (report.regression) throw RegressionFound(report.mode == "exact" ? "results differ" : "regression found");
}

}  // namespace

void setup_compare(CLI::App& sub) {
  auto c = std::make_shared<CompareCommand>();
  sub.add_option("new", c->new_path, "new result: a train result file, a sweep folder or its index.json")->required();
  sub.add_option("reference", c->ref_path, "reference result of the same kind")->required();
  sub.add_option("--mode", c->o.mode, "exact: the same numbers (to --tolerance); stat: tests across repeats")
      ->check(CLI::IsMember({"exact", "stat"}))
      ->capture_default_str();
  sub.add_option("--tolerance", c->o.tolerance, "exact: largest accepted |new - reference| of a number")
      ->capture_default_str();
  sub.add_option("--alpha", c->o.alpha, "stat: significance level of the whole family of tests")->capture_default_str();
  sub.add_option("--test", c->o.test,
                 "stat: mwu (a one-sided rank test: Wilcoxon signed-rank on repeats paired by seed, Mann-Whitney U "
                 "otherwise) or bootstrap (CI of the mean paired difference, or of the difference of means)")
      ->check(CLI::IsMember({"mwu", "bootstrap"}))
      ->capture_default_str();
  sub.add_flag(
      "--unpaired", [c](std::int64_t) { c->o.paired = false; },
      "stat: never pair repeats, even when both sides ran the same seeds");
  sub.add_option("--correction", c->o.correction, "stat: holm or none, over every (experiment, metric) test")
      ->check(CLI::IsMember({"holm", "none"}))
      ->capture_default_str();
  sub.add_option("--min-effect", c->o.min_effect,
                 "stat: smallest worsening of the mean (metric units) that counts as a regression")
      ->capture_default_str();
  sub.add_option("--metric", c->o.metrics,
                 "stat: metrics to test (repeatable): best, final, levels (the plant's), to_NAME")
      ->take_all()
      ->expected(1);
  sub.add_option("--allow-diff", c->o.allow_diff,
                 "a config key that may differ, dotted or as a pointer; a section covers its keys (repeatable)")
      ->take_all()
      ->expected(1);
  sub.add_option("--resamples", c->o.resamples, "stat: bootstrap resamples")->capture_default_str();
  sub.add_option("--seed", c->o.seed, "stat: seed of the bootstrap")->capture_default_str();
  sub.add_option("--list", c->o.max_listed, "exact: differences listed per experiment")->capture_default_str();
  sub.add_option("--json", c->json_out, "also write the comparison as JSON to this file");
  sub.callback([c] { run_compare(*c); });
}

}  // namespace pgbench::cli
