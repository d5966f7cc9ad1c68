#pragma once
// Comparing result files for regression checks: `exact` (same config and seeds must give the
// same numbers, to a tolerance) and `stat` (per metric, a test across repeats with a direction:
// worse is a regression, better is reported and passes). Inputs are `train` result files or
// sweeps (a sweep folder or its index.json); experiments are matched by name.
#include <cstdint>
#include <string>
#include <vector>

#include "io/output.hpp"
#include "stats/hypothesis.hpp"
#include "stats/level.hpp"

namespace pgbench {

// One experiment's result document.
struct ResultDoc {
  std::string name;    // experiment name (a single run: "run")
  std::string source;  // the file it came from
  Json doc;
  Json config;                // the echo of what ran (echo_json of the checked config), whatever the file's version
  std::vector<Level> levels;  // its summary's levels (the plant's, or protocol.levels)
  int schema_version = 0;     // the file's (ResultFile::schema_version)
};

struct ResultSet {
  bool sweep = false;
  std::string source;
  std::vector<ResultDoc> experiments;
};

// Reads a result file, a sweep's index.json or a sweep folder. Throws InputError (missing or
// unreadable) or ConfigError (not a pgbench result).
ResultSet load_results(const std::string& path);

struct CompareOptions {
  std::string mode = "exact";  // exact | stat
  double tolerance = 0.0;      // exact: largest accepted |new - reference|
  double alpha = 0.05;         // stat: significance level of the family
  // stat: mwu (a rank test: Wilcoxon signed-rank when paired, Mann-Whitney U otherwise) |
  // bootstrap (CI of the mean paired difference when paired, of the difference of means otherwise)
  std::string test = "mwu";
  // stat: pair repeats by seed when both sides ran the same seeds (the configs are already equal
  // outside --allow-diff, so repeat k shares its initial controller and test set); false: never
  bool paired = true;
  std::string correction = "holm";      // stat: holm | none, over all (experiment, metric) tests
  double min_effect = 0.0;              // stat: smallest worsening of the mean that counts (metric units)
  std::vector<std::string> allow_diff;  // config keys (dotted or pointer; a prefix covers a section)
  // "levels": to_NAME for each level of the experiment's summary (the cart-pole: to_-120, to_-80)
  std::vector<std::string> metrics{"best", "final", "levels"};
  int resamples = 10000;        // bootstrap resamples
  std::uint64_t seed = 1;       // bootstrap stream
  std::size_t max_listed = 10;  // exact: differences listed per experiment
};

// A value of a config as messages show it: compact JSON, "(missing)" for an absent one.
std::string json_text(const Json& j);

// The metric names `stat` understands, with their meaning, for --help and validation.
std::vector<std::pair<std::string, std::string>> compare_metrics();

struct ConfigDifference {
  std::string pointer;
  Json new_value, ref_value;
  bool allowed = false;
};

struct ValueDifference {
  std::string pointer;
  Json new_value, ref_value;
  double abs_diff = 0.0;  // NaN when the values are not both numbers
};

struct ExperimentComparison {
  std::string name;
  std::vector<ConfigDifference> config;
  std::size_t values_compared = 0;
  std::size_t values_differing = 0;
  double max_abs_diff = 0.0;
  std::vector<ValueDifference> listed;  // the first CompareOptions::max_listed differences
};

struct MetricTest {
  std::string experiment, metric;
  bool higher_is_better = true;
  std::vector<double> new_values, ref_values;  // one per repeat
  int new_unreached = 0, ref_unreached = 0;    // level metrics: repeats that never reached it
  double new_median = 0.0, ref_median = 0.0;
  double mean_diff = 0.0;  // mean(new) - mean(reference)
  Interval ci;             // bootstrap interval of mean_diff at the decision level
  double ci_level = 0.95;
  bool paired = false;                   // the repeats were paired by seed
  MannWhitney mw;                        // x = new, y = reference (unpaired)
  SignedRank wsr;                        // x = new, y = reference (paired)
  double p_worse = 1.0, p_better = 1.0;  // one-sided, before adjustment
  double p_worse_adj = 1.0, p_better_adj = 1.0;
  std::string verdict;  // regression | improvement | no change
};

struct CompareReport {
  std::string mode, new_source, ref_source;
  std::vector<ExperimentComparison> experiments;  // those on both sides, compared
  std::vector<std::string> only_new, only_ref;    // experiments of one side only: listed, not compared
  std::vector<MetricTest> tests;
  std::vector<std::string> warnings;
  bool regression = false;
};

// Compares NEW against REFERENCE: the experiments both hold (the others are listed). Throws
// UsageError when they cannot be compared: different kinds (run vs sweep), no experiment in
// common, or configs that differ outside `allow_diff` (the message names each key). In stat mode
// the root seed may differ too: repeats are samples, compared unpaired when the seeds differ.
// A difference declared allowed is not counted as a difference, nor are the values it alone
// determines (a run's seed under protocol.seed).
CompareReport compare_results(const ResultSet& news, const ResultSet& refs, const CompareOptions& o);

// A readable table of the comparison (stdout).
std::string format_compare_report(const CompareReport& r, const CompareOptions& o);
// The same as JSON (for --json).
Json compare_report_json(const CompareReport& r, const CompareOptions& o);

}  // namespace pgbench
