// pgbench sweep: many experiments as one job list on the thread pool. Every finished job is kept
// as its own file, so a sweep resumes where it stopped, runs in shards (--shard, Slurm job
// arrays, GNU parallel) and is merged by `pgbench merge` (docs/cluster.md).
#include "sweep/sweep.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>

#include "cli/common.hpp"
#include "cli/progress.hpp"
#include "cli/sweep_run.hpp"
#include "core/error.hpp"
#include "io/folder.hpp"
#include "io/jobfile.hpp"
#include "rollout/rollout.hpp"
#include "runner/signals.hpp"
#include "runner/thread_pool.hpp"

namespace pgbench::cli {
namespace {

struct SweepOptions {
  std::string sweep_file, preset, output = "sweep", shard, job;
  bool force = false;
  std::vector<std::string> sets;
  int threads = 0, seeds = 0, episodes = 0;
  std::uint64_t seed = 1;
  bool list = false;
};

struct Shard {
  std::size_t index = 0, count = 1;
};

bool parse_size(const std::string& s, std::size_t& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !parse_size(text.substr(0, slash), s.index) ||
      !parse_size(text.substr(slash + 1), s.count) || s.count == 0 || s.index >= s.count)
    throw UsageError("--shard " + text + ": expected i/N with 0 <= i < N, e.g. --shard 0/4");
  return s;
}

// The shard of a Slurm array task: (SLURM_ARRAY_TASK_ID - MIN) / STEP of SLURM_ARRAY_TASK_COUNT.
std::optional<Shard> slurm_shard() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  if (!id) return std::nullopt;
  auto num = [](const char* name, std::size_t fallback) {
    const char* v = std::getenv(name);
    std::size_t x = fallback;
    if (v && !parse_size(v, x)) throw UsageError(std::string(name) + "=" + v + ": not a whole number");
    return x;
  };
  const std::size_t task = num("SLURM_ARRAY_TASK_ID", 0), min = num("SLURM_ARRAY_TASK_MIN", 0),
                    step = num("SLURM_ARRAY_TASK_STEP", 1), count = num("SLURM_ARRAY_TASK_COUNT", 0);
  if (count == 0 || step == 0 || task < min || (task - min) % step != 0 || (task - min) / step >= count)
    throw UsageError("Slurm array task " + std::string(id) +
                     " is not one of a contiguous range (use --array=0-N, or pass --shard i/N)");
  return Shard{(task - min) / step, count};
}

// A word as the shell reads it back.
std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-+=.,/:@%") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// This command line without --list, --shard and --job, plus --job ID.
std::string job_command(const std::vector<std::string>& argv, const std::string& id) {
  std::string cmd;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (i > 0 && a == "--list") continue;
    if (i > 0 && (a == "--shard" || a == "--job")) {
      ++i;
      continue;
    }
    if (i > 0 && (a.rfind("--shard=", 0) == 0 || a.rfind("--job=", 0) == 0)) continue;
    cmd += (cmd.empty() ? "" : " ") + shell_quote(a);
  }
  return cmd + " --job " + shell_quote(id);
}

void run_sweep_command(const SweepOptions& o, const CLI::App& sub) {
  if (sub.count("--shard") && sub.count("--job")) throw UsageError("--shard and --job exclude each other");
  // a bare `pgbench sweep` would start the full default protocol (20 x 50,000) into ./sweep
  if (o.sweep_file.empty() && o.preset.empty() && o.sets.empty())
    throw UsageError(
        "sweep: nothing to sweep; give a sweep file, a --preset or --set axes, e.g. pgbench sweep "
        "presets/ci-sweep.json "
        "-o results/ci (pgbench help sweep)");
  std::vector<std::string> plain;
  std::vector<SweepAxis> axes;
  split_sets(o.sets, plain, axes);
  SweepManifest m;
  m.sweep = o.sweep_file;
  std::vector<std::string> warnings;
  m.experiments = expand_sweep(
      o.sweep_file, o.preset, plain, axes,
      [&](Config& c) {
        if (sub.count("--seeds")) c.protocol.repeats = o.seeds;
        if (sub.count("--episodes")) c.protocol.episodes = o.episodes;
        if (sub.count("--seed")) c.protocol.seed = o.seed;
      },
      &warnings);
  // each experiment reads the same files: say each deprecation once
  std::sort(warnings.begin(), warnings.end());
  warnings.erase(std::unique(warnings.begin(), warnings.end()), warnings.end());
  for (const auto& w : warnings) spdlog::warn("{}", w);
  check_experiment_names(m.experiments);
  m.hash = sweep_definition_hash(m.experiments);
  const auto all = sweep_jobs(m.experiments);
  const int threads = o.threads > 0 ? o.threads : hardware_threads();
  RunContext ctx = make_context(threads);
  for (const auto& e : m.experiments) record_external(ctx, e.config);

  if (o.list) {
    // index, id, config hash, the command that runs the job alone, and whether the output
    // folder holds its job file already (tab-separated; a header only on a terminal, so that
    // `cut -f4` and `cut -f1` stay the commands and the ids)
    std::vector<SweepJob> todo;
    std::error_code ec;
    if (std::filesystem::is_directory(o.output, ec))
      todo = pending_jobs(m.experiments, all, o.output);
    else
      todo = all;
    std::set<std::string> pending;
    for (const auto& j : todo) pending.insert(j.id);
    std::string text = isatty(fileno(stdout)) ? "index\tid\tconfig hash\tcommand\tstatus\n" : "";
    for (const auto& j : all)
      text += std::to_string(j.index) + "\t" + j.id + "\t" + j.hash + "\t" + job_command(ctx.argv, j.id) + "\t" +
              (pending.count(j.id) ? "todo" : "done") + "\n";
    write_output("-", text);
    return;
  }

  // which jobs: one (--job), a shard (--shard, or the Slurm array task), or all
  std::vector<SweepJob> selected;
  std::string what = "all jobs";
  std::optional<Shard> shard;
  if (sub.count("--shard")) shard = parse_shard(o.shard);
  if (!shard && !sub.count("--job")) shard = slurm_shard();
  if (sub.count("--job")) {
    std::size_t index = 0;
    for (const auto& j : all)
      if (j.id == o.job || (parse_size(o.job, index) && j.index == index)) selected.push_back(j);
    if (selected.empty())
      throw UsageError("--job " + o.job + ": no such job (pgbench sweep ... --list shows the " +
                       std::to_string(all.size()) + " jobs)");
    what = "job " + selected.front().id;
  } else if (shard && shard->count > 1) {
    for (const auto& j : all)
      if (j.index % shard->count == shard->index) selected.push_back(j);
    what = "shard " + std::to_string(shard->index) + "/" + std::to_string(shard->count);
  } else {
    selected = all;
  }
  const bool whole = selected.size() == all.size() && !sub.count("--job");

  const std::filesystem::path dir(o.output);
  if (whole) {
    WholeSweepOptions w;
    w.threads = threads;
    w.replace_other = o.force;
    run_whole_sweep(m, dir, ctx, w);
    return;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) throw OutputError("cannot create the output folder " + o.output);
  // shards and single jobs write only their own job files, so several may run at once (shared)
  const FolderLock lock(dir, FolderLock::Mode::kShared, "sweep");
  check_writable((dir / "index.json").string());
  if (const auto old = other_sweep_in(dir, m)) {
    if (!o.force) throw other_sweep_error("sweep", dir, *old);
    throw UsageError("sweep: --force replaces another sweep's results: run the whole sweep, not a shard");
  }
  LogObserver log;
  write_sweep_manifest(dir, m, &log);
  if (const auto n = remove_stale_temporaries(dir, std::chrono::seconds(60)))
    spdlog::info("sweep: removed {} temporary files left by a killed run", n);
  const auto todo = pending_jobs(m.experiments, selected, dir, &log);
  std::int64_t episodes = 0;
  for (const auto& j : todo) episodes += m.experiments[j.experiment].config.protocol.episodes;
  spdlog::info("sweep: {} experiments, {} jobs; {}: {} to run, {} already done, on {} thread{}", m.experiments.size(),
               all.size(), what, todo.size(), selected.size() - todo.size(), threads, threads == 1 ? "" : "s");
  Progress progress("sweep", todo.size(), episodes);
  const std::atomic<bool>* stop = install_stop_handlers();
  const PlantSteps steps0 = plant_steps_now();
  std::vector<JobFailure> failures;
  const std::size_t finished =
      run_sweep_jobs(m.experiments, todo, dir, m.hash, ctx, threads, &progress, stop, &failures);
  progress.finish();
  if (finished + failures.size() < todo.size())
    throw Interrupted(fmt::format("sweep: interrupted; {} of {} jobs finished and kept in {}; the same command resumes",
                                  finished, todo.size(), (dir / "jobs").string()));
  raise_job_failures("sweep", failures, finished, dir);
  log_plant_steps("sweep", steps0, progress.elapsed_s());
  // "done" is read back from the folder, not assumed: every job of this part has its job file,
  // and the line says whether the whole sweep is done (other shards may still be running)
  // one pass over the folder's job files: this part's are among the sweep's
  const auto left_all = pending_jobs(m.experiments, all, dir);
  std::vector<SweepJob> mine;
  for (const auto& j : left_all)
    if (std::any_of(selected.begin(), selected.end(), [&](const SweepJob& s) { return s.index == j.index; }))
      mine.push_back(j);
  if (!mine.empty())
    throw OutputError(
        fmt::format("sweep: {}: {} of its {} jobs have no readable job file in {} after the run (first: {})", what,
                    mine.size(), selected.size(), (dir / "jobs").string(), mine.front().id));
  const std::size_t left = left_all.size();
  if (left == 0)
    spdlog::info("sweep: {} done ({:.1f} s); every job of the sweep is done: pgbench merge {} writes the results", what,
                 progress.elapsed_s(), o.output);
  else
    spdlog::info(
        "sweep: {} done ({:.1f} s); {} of the sweep's {} jobs are still to run (other shards); "
        "pgbench merge {} writes the results when they are",
        what, progress.elapsed_s(), left, all.size(), o.output);
}

}  // namespace

void setup_sweep(CLI::App& sub) {
  auto o = std::make_shared<SweepOptions>();
  sub.add_option("sweep", o->sweep_file, "sweep file (JSON: base, set, experiments, axes); see docs/usage.md");
  sub.add_option("--preset", o->preset, "base preset applied before the sweep file's");
  sub.add_option("--set", o->sets, "override for every experiment; k=v1,v2,... adds an axis (repeatable)")
      ->take_all()
      ->expected(1);
  sub.add_option("--seeds", o->seeds, "repeats of every experiment (protocol.repeats)")->default_str(kPresetDefault);
  sub.add_option("--episodes", o->episodes, "training episodes of every experiment (protocol.episodes)")
      ->default_str(kPresetDefault);
  sub.add_option("--seed", o->seed, "root seed of every experiment (protocol.seed)")->default_str(kPresetDefault);
  sub.add_option("--threads", o->threads, "worker threads (0, the default: all cores); results do not depend on it");
  sub.add_option("-o,--output", o->output, "output folder (default ./sweep)");
  sub.add_flag("--list", o->list, "print the job list (index, id, config hash, command) and run nothing");
  sub.add_option("--shard", o->shard,
                 "run only the jobs whose index is i mod N (i/N, 0-based: 0/4 .. 3/4); default: the Slurm array task, "
                 "if any");
  sub.add_option("--job", o->job, "run one job, by id (experiment/repeat) or index");
  sub.add_flag("--force", o->force,
               "the output folder may hold another sweep: remove that sweep's files (those its manifest lists "
               "unchanged, and the job files of experiments this sweep has not); nothing else");
  sub.callback([o, &sub] { run_sweep_command(*o, sub); });
}

}  // namespace pgbench::cli
