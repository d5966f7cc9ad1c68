#pragma once
// The whole job list of a sweep run into one folder: the path of `pgbench sweep` without
// --shard or --job, shared with `pgbench tune`, whose rounds are sweeps into one folder.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "experiment/train.hpp"
#include "io/context.hpp"
#include "sweep/sweep.hpp"

namespace pgbench::cli {

struct WholeSweepOptions {
  int threads = 1;
  bool replace_other = false;  // --force: the folder may hold another sweep, whose files are replaced
  // a sweep of this name (the `sweep` of its manifest) in the folder is replaced without --force:
  // tune's own earlier round; empty: none
  std::string own_sweep;
  bool lock = true;  // take the folder's lock (false: the caller holds it)
  std::string command = "sweep";
};

// The refusal of a folder that holds another sweep's results (`old`), naming it.
OutputError other_sweep_error(const std::string& command, const std::filesystem::path& dir, const SweepManifest& old);

// The process's plant-step counters (rollout.hpp): the steps of its episodes, and of those the
// steps the early exit did not simulate.
struct PlantSteps {
  std::uint64_t taken = 0, skipped = 0;
};
PlantSteps plant_steps_now();
// Logs "CMD: N plant steps in S s, P% of them skipped by the early exit; R simulated per second"
// for the steps taken since `since` (R counts the steps simulated, not those skipped).
void log_plant_steps(const std::string& command, PlantSteps since, double seconds);

// Runs every job of `m` without a valid job file in `dir`, then writes the sweep's outputs there
// and returns their digests (in experiment order). Interrupted when a signal stops it (finished jobs are
// kept; the same command resumes); OutputError for a folder it may not write.
std::vector<ExperimentDigest> run_whole_sweep(const SweepManifest& m, const std::filesystem::path& dir, RunContext ctx,
                                              const WholeSweepOptions& o);

}  // namespace pgbench::cli
