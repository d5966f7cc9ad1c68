#pragma once
// Sweeps: many experiments as one job list. A sweep file names a base preset, a list of named
// experiments and/or axes whose cartesian product is taken; command-line `--set k=v1,v2` adds
// axes too. Experiment order, names and seeds follow from the definition alone.
#include <string>
#include <vector>

#include "config/config.hpp"
#include "config/load.hpp"
#include "experiment/train.hpp"

namespace pgbench {

struct SweepExperiment {
  std::string name;
  Config config;  // resolved and validated
};

struct SweepAxis {
  std::string key;                  // dotted or pointer
  std::vector<std::string> values;  // each as it would follow `--set key=`
};

// Reads a sweep file (empty path: a single experiment from `base_preset`), adds `axes` and the
// plain overrides `sets`, and returns the experiments in definition order. `apply_flags` runs
// on every config after the file and the overrides (dedicated flags). Throws ConfigError.
std::vector<SweepExperiment> expand_sweep(const std::string& sweep_path, const std::string& base_preset,
                                          const std::vector<std::string>& sets, const std::vector<SweepAxis>& axes,
                                          const std::function<void(Config&)>& apply_flags);

// Splits command-line `--set` values into plain overrides and axes (`k=v1,v2`; a value that
// starts with '[' or '{' is never split).
void split_sets(const std::vector<std::string>& sets, std::vector<std::string>& plain, std::vector<SweepAxis>& axes);

class Progress;
// Runs every (experiment, repeat) as one job on the pool; outputs in experiment order.
std::vector<TrainOutput> run_sweep(const std::vector<SweepExperiment>& experiments, int threads, Progress* progress);

// The summary table with the paper's columns, as CSV and as Markdown.
std::string sweep_summary_csv(const std::vector<SweepExperiment>& ex, const std::vector<TrainOutput>& out);
std::string sweep_summary_markdown(const std::vector<SweepExperiment>& ex, const std::vector<TrainOutput>& out);

}  // namespace pgbench
