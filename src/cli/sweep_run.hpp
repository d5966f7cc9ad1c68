#pragma once
// The whole job list of a sweep run into one folder: the path of `pgbench sweep` without
// --shard or --job, shared with `pgbench tune`, whose rounds are sweeps into one folder.
#include <filesystem>
#include <string>
#include <vector>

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

// Runs every job of `m` without a valid job file in `dir`, then writes the sweep's outputs there
// and returns them (in experiment order). Interrupted when a signal stops it (finished jobs are
// kept; the same command resumes); OutputError for a folder it may not write.
std::vector<TrainOutput> run_whole_sweep(const SweepManifest& m, const std::filesystem::path& dir, RunContext ctx,
                                         const WholeSweepOptions& o);

}  // namespace pgbench::cli
