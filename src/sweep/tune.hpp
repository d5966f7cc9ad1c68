#pragma once
// Tuning on an equal budget (`pgbench tune`, docs/usage.md#tuning). A tune file names, per
// method, a preset and at most three keys, each with a log grid and bounds; every method's grid
// has the same number of configurations (the file's `configurations`), so no method wins by more
// tries. The grids run as one sweep (the sweep machinery: job files, resume, the folder's
// rules). The pick of a method is the configuration with the fewest diverged repeats and, among
// those, the highest interquartile mean of the final test cost (stats/aggregate.hpp's
// ranks_above; ties: the first in grid order). A pick at an edge of a key's
// grid extends that key by one log step, and the new configurations run, round after round,
// until every pick is interior to its grids or stopped at a key's bound or at the extension cap.
// What was extended, and where each key stopped, is recorded in DIR/picks.json (its reader
// below), which the report's tuning section states.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/json.hpp"
#include "experiment/train.hpp"
#include "io/tune_picks.hpp"
#include "sweep/sweep.hpp"

namespace pgbench {

struct TuneMethod {
  std::string name;         // the method's experiments are "<name>@<values>"
  std::string preset_file;  // as the tune file names it; "(inline)" for a preset object
  Json preset;              // the preset's contents, written inline into the generated sweep
  Json set;                 // the method's own overrides (an object, possibly empty)
  std::vector<TuneKey> keys;
};

struct TuneSpec {
  std::string source, description;
  Json base;               // a preset under every method's (the plant and protocol); null: none
  Json set;                // overrides of every experiment: the tuning protocol (repeats, seed, ...)
  int configurations = 0;  // each method's grid size, the equal budget
  int max_extensions = 4;  // per key and side
  std::vector<TuneMethod> methods;
};

// Reads a tune file (ConfigError naming the file and the JSON pointer of what is wrong).
TuneSpec read_tune_spec(const std::string& path);

// The log step of a key's grid: (last / first)^(1/(n - 1)).
double log_step(const TuneKey& k);

// The configurations of a method in grid order (the first key outermost, each ascending).
std::vector<std::vector<double>> grid_of(const TuneMethod& m);
// "vpg-rprop@0.1_0.3"
std::string tune_experiment_name(const TuneMethod& m, const std::vector<double>& values);

// The sweep file of the grids as they stand: every method's configurations, presets inline.
Json tune_sweep_json(const TuneSpec& spec);

// The sweep's experiments of the grids as they stand (tune_sweep_json expanded, every config
// resolved and validated); `sweep_path` names the generated sweep file. Throws ConfigError.
std::vector<SweepExperiment> expand_tune(const TuneSpec& spec, const std::string& sweep_path);

// The pick among a method's configurations, from the sweep's experiments and their outputs.
TunePick pick_of(const TuneMethod& m, const std::vector<SweepExperiment>& experiments,
                 const std::vector<ExperimentDigest>& outputs);
// Extends each key whose grid the pick sits at an edge of by one log step, and records where it
// stopped; returns whether any key was extended. `valid` (if given) says whether the method's
// grid with the new value is one the method accepts; a value it refuses is not added, and the
// key stops there as at a bound.
bool extend_grids(TuneMethod& m, const TunePick& pick, int max_extensions,
                  const std::function<bool(const TuneMethod&)>& valid = {});
// Whether every configuration of the method's grid resolves and validates (within `spec`'s base
// and set); `why` receives the first refusal.
bool method_grid_valid(const TuneSpec& spec, const TuneMethod& m, std::string* why = nullptr);

// The picks file of a finished tuning: the grids as they ended, and each method's pick.
TunePicks tune_picks(const TuneSpec& spec, const std::vector<TunePick>& picks);

}  // namespace pgbench
