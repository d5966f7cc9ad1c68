#pragma once
// Training over repeats: each repeat is one job on the thread pool; results are gathered in
// repeat order, and the statistics over repeats are computed from them.
#include <vector>

#include "experiment/learn.hpp"
#include "registry/run_config.hpp"
#include "runner/observer.hpp"
#include "stats/stats.hpp"

namespace pgbench {

struct TrainOutput {
  std::vector<RunResult> runs;    // in repeat order
  std::vector<CurvePoint> curve;  // statistics over repeats per evaluation point
  CurveSummary summary;
};

// The repeats that diverged (a failed one, an external program's fault, is not counted).
int diverged_count(const TrainOutput& out);

// The levels of a run's summary: protocol.levels when set (absolute levels), else the plant's
// own (Plant::levels for the protocol's test episodes).
std::vector<Level> summary_levels(const Config& cfg);
// The same with the config's plant already made.
std::vector<Level> summary_levels(const Config& cfg, const Plant& plant);

// Aggregates finished runs (used by train and sweep); the curve and summary are over the runs
// that did not fail.
TrainOutput aggregate_runs(const Config& cfg, std::vector<RunResult> runs);

// Runs cfg.protocol.repeats repeats on `threads` threads, telling `observer` (if given) of
// episodes and finished repeats. When `*stop` becomes true before every repeat has finished, the
// run ends early and returns an empty output (no runs).
TrainOutput train(const Config& cfg, int threads, Observer* observer = nullptr,
                  const std::atomic<bool>* stop = nullptr);

}  // namespace pgbench
