#pragma once
// The one reader of train result files (a train -o file, a sweep's <experiment>.json): every
// field checked against the schema (io/results.hpp writes it) and against the dimensions of the
// config the file echoes. The echo must be the whole resolved config: a result is evaluated,
// compared and reported with the config it was learned with, or refused, never with defaults
// filling a gap. Errors are ConfigError naming the file and the JSON pointer (exit 65).
#include <optional>
#include <string>
#include <vector>

#include "experiment/learn.hpp"
#include "io/checked_json.hpp"
#include "policy/linear_policy.hpp"
#include "registry/run_config.hpp"
#include "stats/stats.hpp"

namespace pgbench {

// The versions of result files (core/file_kind.hpp: kind "train"). Version 3 opens with the
// envelope and its summary has final and diverged; version 2 ("format": "pgbench-result/2") echoes
// only the chosen components' sections; version 1 ("pgbench-result/1", or no "format": older
// still) echoed every section. All are read; any other is refused.
inline constexpr const char* kResultFormatV2 = "pgbench-result/2";
inline constexpr const char* kResultFormatV1 = "pgbench-result/1";

struct ResultRun {
  RunResult run;  // repeat, seed, parameters (NaN for a non-finite one), offset, status, curve
  // a plant with a closed form: present when the file has them (NaN for null)
  std::optional<double> final_exact_cost, optimality_gap;
};

struct ResultSummary {
  CurveSummary curve;                       // curve.reached: the file's episodes_to, in its order
  std::optional<double> optimum_cost;       // with the gap's mean and IQM over `gap_runs` runs
  std::optional<double> gap_mean, gap_iqm;  // nullopt: infinite (diverged runs count as +inf)
  int gap_runs = 0;
  int gap_infinite = 0;  // runs whose gap is +inf (diverged); absent before it was written: 0
  double final = 0.0;    // the mean cost at the last evaluation point (NaN: null)
  int diverged = 0;      // repeats that diverged (version 3; before, counted from the runs)
};

struct ResultFile {
  std::string source;
  int schema_version = 0;  // 0: a file without "format"
  Json doc;                // the whole file, checked: for exact comparisons and reports of its context
  Config config;           // the config it echoes, resolved and validated
  ParamLayout layout;
  std::vector<Level> levels;    // its config's summary levels (summary_levels), computed once here
  std::vector<ResultRun> runs;  // runs[k].run.repeat == k
  std::vector<CurvePoint> curve;
  ResultSummary summary;
};

// Reads and checks a result file (InputError when it cannot be read, ConfigError when it is
// not a valid result).
ResultFile read_result_file(const std::string& path);
// The same for a document already parsed (`source` names it in messages).
ResultFile parse_result(Json doc, const std::string& source);

// What an echo may hold: exactly what ran (this version's echo_json), or that with settings of
// components that did not run beside it (an earlier version echoed every section it had).
enum class Echo { kExact, kWithForeign };
// Loads an echoed config: strictly, then resolved and validated; every key of what ran must be
// present, each equal to what it resolves to. `at` names the echo.
Config config_from_echo(const JsonIn& at, Use use = Use::kLearning, Echo kind = Echo::kExact);

// Whether the configured method's controller is affine (has an offset u_0, as ARS V2's).
bool method_has_offset(const Config& cfg, const ParamLayout& layout);

// A run against the config it ran: its repeat in [0, repeats), its seed the repeat's, the
// parameters the layout's size, an offset exactly when the method has one (`affine`,
// method_has_offset: action_dim values), the evaluation points the protocol's, and a consistent
// status. `at` names the run.
void check_run(const RunResult& r, const Config& cfg, const ParamLayout& layout, bool affine, const JsonIn& at);

}  // namespace pgbench
