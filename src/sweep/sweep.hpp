#pragma once
// Sweeps: many experiments as one job list. Implemented in one file per concern: the sweep file
// (definition.cpp), the job list and manifest (jobs.cpp), running (run.cpp), merging (merge.cpp)
// and the summary tables (tables.cpp). A sweep file names a base preset, a list of named
// experiments and/or axes whose cartesian product is taken; command-line `--set k=v1,v2` adds
// axes too. Experiment order, names and seeds follow from the definition alone.
#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config/load.hpp"
#include "experiment/train.hpp"
#include "io/context.hpp"
#include "io/jobfile.hpp"
#include "registry/run_config.hpp"
#include "runner/observer.hpp"

namespace pgbench {

// A sweep's learning curves, gzip-compressed (io/gzip.hpp; pandas, R and DuckDB read it as it
// is). Earlier versions wrote them plain as curves.csv, which a sweep removes when it is its own.
inline constexpr const char* kCurvesName = "curves.csv.gz";
inline constexpr const char* kOldCurvesName = "curves.csv";

struct SweepExperiment {
  std::string name;
  Config config;  // resolved and validated
  // for people (report legends): the sweep file's "description" of the experiment, else that of
  // its last preset with one, with the axes' values added; empty when neither has one. Not part
  // of the definition hash: a description never changes a result.
  std::string description;
};

struct SweepAxis {
  std::string key;                  // dotted or pointer
  std::vector<std::string> values;  // each as it would follow `--set key=`
};

// Reads a sweep file (empty path: a single experiment from `base_preset`), adds `axes` and the
// plain overrides `sets`, and returns the experiments in definition order. `apply_flags` runs
// on every config after the file and the overrides (dedicated flags). Deprecation warnings (keys
// read at their old places) are appended to `warnings` when given, once per experiment. `doc`:
// the sweep file's content, already at hand (`sweep_path` then only names it and the folder of
// its presets). Throws ConfigError.
std::vector<SweepExperiment> expand_sweep(const std::string& sweep_path, const std::string& base_preset,
                                          const std::vector<std::string>& sets, const std::vector<SweepAxis>& axes,
                                          const std::function<void(Config&)>& apply_flags,
                                          std::vector<std::string>* warnings = nullptr, const Json* doc = nullptr);

// Splits command-line `--set` values into plain overrides and axes (`k=v1,v2`; a value that
// starts with '[' or '{' is never split).
void split_sets(const std::vector<std::string>& sets, std::vector<std::string>& plain, std::vector<SweepAxis>& axes);

// ---- jobs, shards, resume and merge -------------------------------------------------------
// A job is one (experiment, repeat). Its index is its place in the flattened list (experiments
// in definition order, repeats ascending), its id "<experiment>/<repeat>". Each finished job is
// stored as DIR/jobs/<experiment>/<repeat>.json (io/jobfile.hpp); DIR/jobs/sweep.json (the
// manifest) holds the sweep's definition: its hash, its experiments and their resolved configs.
struct SweepJob {
  std::size_t index = 0;
  std::size_t experiment = 0;
  int repeat = 0;
  std::string id;
  std::string hash;  // job_config_hash
};
std::vector<SweepJob> sweep_jobs(const std::vector<SweepExperiment>& experiments);

// The hash of the sweep's definition: every experiment's name and resolved config, in order.
// It does not depend on how the sweep is run (shards, threads, output folder).
std::string sweep_definition_hash(const std::vector<SweepExperiment>& experiments);

// Throws ConfigError for a name that cannot be a file or folder name.
void check_experiment_names(const std::vector<SweepExperiment>& experiments);

std::filesystem::path job_file_path(const std::filesystem::path& dir, const std::string& experiment, int repeat);

struct SweepManifest {
  std::string hash;
  std::string sweep;  // the sweep file as given (copied into index.json)
  std::vector<SweepExperiment> experiments;
};
// Writes DIR/jobs/sweep.json unless it already holds the same text; warns when it replaces
// another sweep's manifest.
void write_sweep_manifest(const std::filesystem::path& dir, const SweepManifest& m, Observer* observer = nullptr);
// The sweep whose manifest `dir` holds when that is another sweep than `m` (another definition
// hash); nullopt when the folder holds none, or `m` itself. A manifest that cannot be read is
// another sweep with an empty hash and name.
std::optional<SweepManifest> other_sweep_in(const std::filesystem::path& dir, const SweepManifest& m);
// Removes the files of the sweep `old` from `dir` that are pgbench's (io/folder.hpp): every file
// the folder's manifest lists unchanged (old's results, index, summaries, report and figures),
// and the job files (recognised by their header) of old's experiments that `m` has not, with
// their job folders when nothing else is left in them. Job files of experiments both share
// stay: a job is taken only when its config hash matches. Anything else stays, and is named in
// `left` (changed files, other files in old's job folders). Returns the files removed.
std::size_t remove_sweep_files(const std::filesystem::path& dir, const SweepManifest& old, const SweepManifest& m,
                               std::vector<std::string>* left = nullptr);
// Reads DIR/jobs/sweep.json: InputError when it is missing, ConfigError when it is corrupt.
SweepManifest read_sweep_manifest(const std::filesystem::path& dir);

// The jobs of `selected` that have no valid job file in `dir` yet (logs why a file is not
// taken: corrupt, another config hash, ...).
std::vector<SweepJob> pending_jobs(const std::vector<SweepExperiment>& experiments,
                                   const std::vector<SweepJob>& selected, const std::filesystem::path& dir,
                                   Observer* observer = nullptr);

// A job whose external method failed: no job file, so that a resume runs it again.
struct JobFailure {
  std::string id;  // SweepJob::id
  MethodFault fault;
};

// Runs `jobs` on the pool and writes each job file atomically as soon as its job finishes.
// When `*stop` becomes true, running jobs end at their next update or evaluation point and are dropped;
// finished ones are kept. A job whose method failed is added to `*failures` (in job order) and
// gets no job file. Returns how many jobs finished.
std::size_t run_sweep_jobs(const std::vector<SweepExperiment>& experiments, const std::vector<SweepJob>& jobs,
                           const std::filesystem::path& dir, const std::string& sweep_hash, const RunContext& ctx,
                           int threads, Observer* observer, const std::atomic<bool>* stop,
                           std::vector<JobFailure>* failures);

// Runs every job in memory, without job files, and aggregates: the numbers a sweep writes
// (used by pgbench_bench to time a reference sweep). A failed job throws MethodFailed.
std::vector<TrainOutput> run_sweep_in_memory(const std::vector<SweepExperiment>& experiments, int threads,
                                             std::size_t group_size = kRepeatsPerGroup);

// The jobs (indices into `jobs`) that run together: consecutive jobs of one experiment, at most
// group_size per group (1: every job alone). Only the speed depends on it, never a result.
std::vector<std::vector<std::size_t>> group_jobs(const std::vector<SweepJob>& jobs, int threads,
                                                 std::size_t group_size = kRepeatsPerGroup);

// A job file that is a finished run of `job` (format, config hash and id match, and the run fits
// `cfg`, the job's config: sizes, evaluation points, seed), or nullopt with the reason in `why`.
std::optional<JobRecord> valid_job(const std::filesystem::path& path, const SweepJob& job, const Config& cfg,
                                   std::string& why);

// The job files that make up a sweep: for each experiment, each of its jobs and the file that
// holds it, in job order; and the sum of the jobs' wall times.
struct SweepJobFiles {
  std::vector<std::vector<std::pair<SweepJob, std::filesystem::path>>> experiments;
  double seconds = 0.0;
};
// Finds every job of `m` in the folders' job files, each read and checked (valid_job) but not
// kept. Throws ConfigError listing the missing and duplicate jobs (found valid in more than one
// folder) when there are any.
SweepJobFiles find_sweep_jobs(const SweepManifest& m, const std::vector<std::filesystem::path>& dirs,
                              Observer* observer = nullptr);
// The outputs of experiments [first, first + count) of `m`, read from their job files again and
// aggregated; the statistics (bootstrap intervals) on `threads` threads, which they do not
// depend on. ConfigError when a file no longer holds its job (it changed since it was found).
std::vector<TrainOutput> load_sweep_experiments(const SweepManifest& m, const SweepJobFiles& files, std::size_t first,
                                                std::size_t count, int threads);

// What the sweep's tables (and the tuner) keep of an experiment once its files are written.
struct ExperimentDigest {
  CurveSummary summary;
  double final = 0.0;          // the mean test cost at the last evaluation point
  int diverged = 0;            // diverged_count
  std::size_t runs = 0;        // its runs, of which
  std::vector<double> finals;  // those with test costs give their last one, in repeat order
};
ExperimentDigest digest_of(const TrainOutput& out);
std::vector<ExperimentDigest> digests_of(const std::vector<TrainOutput>& out);

// The files write_sweep_outputs writes, relative to the folder.
std::vector<std::string> sweep_output_names(const SweepManifest& m);
// The experiments a sweep's writer loads at a time on `threads` threads: one per thread, so that
// the statistics keep the threads busy while memory holds as few experiments as that allows
// (each holds its repeats' curves: two per thread took 1.57x the memory at 40 repeats as at 4).
inline std::size_t sweep_output_batch(int threads) { return static_cast<std::size_t>(threads > 0 ? threads : 1); }
// Gets the outputs of experiments [first, first + count), in order.
using ExperimentLoader = std::function<std::vector<TrainOutput>(std::size_t first, std::size_t count)>;
// Writes the per-experiment result files, index.json, summary.csv, curves.csv.gz and summary.md
// into `dir`, all or none, and lists them in its manifest (io/folder.hpp). The experiments come
// from `load`, `batch` at a time, and each batch is written (its curves a run at a time) before
// the next is loaded: memory holds one batch, never the sweep. OutputError, before anything is
// written, when one of the files exists and is not pgbench's. `command` names the caller.
// Returns each experiment's digest.
std::vector<ExperimentDigest> write_sweep_outputs(const std::filesystem::path& dir, const SweepManifest& m,
                                                  const ExperimentLoader& load, std::size_t batch,
                                                  const RunContext& ctx, const std::string& command = "sweep");

// The swept keys of a sweep: every config key (dotted, "plant.noise_level") whose resolved value
// differs between its experiments, in config order (estimator.method and updater.name aside:
// they are the method and updater columns), with each experiment's value as text
// (strings bare, numbers and arrays as JSON; empty where an experiment's config has no such key).
struct SweptKeys {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;  // [experiment][key]
};
SweptKeys swept_keys(const std::vector<SweepExperiment>& ex);

// The summary table as CSV: experiment, method, updater, one column per swept key, then one
// column per level of the plants' (episodes_to_-120 and episodes_to_-80 for the cart-pole: a
// level's name keeps its sign).
// `keys`: the sweep's swept_keys when the caller has them (else computed here).
std::string sweep_summary_csv(const std::vector<SweepExperiment>& ex, const std::vector<ExperimentDigest>& out,
                              const SweptKeys* keys = nullptr);
// Every learning curve in long format (seaborn's lineplot takes it as it is): experiment,
// method, updater, the swept keys, repeat, seed, episode, cost, status. The header line; the
// identifying columns of an experiment's rows (its values of the swept keys given); and the rows
// of one of its runs, appended to `rows`.
std::string sweep_curves_header(const SweptKeys& keys);
std::string curve_row_prefix(const SweepExperiment& ex, const std::vector<std::string>& swept_values);
void append_curve_rows(std::string& rows, const std::string& prefix, const RunResult& run);
// The summary table with the same columns as Markdown.
std::string sweep_summary_markdown(const std::vector<SweepExperiment>& ex, const std::vector<ExperimentDigest>& out);

}  // namespace pgbench
