#include "cli/sweep_run.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>
#include <optional>

#include "cli/common.hpp"
#include "cli/progress.hpp"
#include "core/error.hpp"
#include "io/folder.hpp"
#include "io/jobfile.hpp"
#include "io/output.hpp"
#include "rollout/rollout.hpp"
#include "runner/signals.hpp"

namespace pgbench::cli {

OutputError other_sweep_error(const std::string& command, const std::filesystem::path& dir, const SweepManifest& old) {
  const std::string held = old.sweep.empty() ? std::string("a sweep") : "the sweep " + old.sweep;
  return OutputError(command + ": " + dir.string() + " holds the results of another sweep (" + held + ", definition " +
                     (old.hash.empty() ? std::string("unreadable") : old.hash) +
                     "); choose another -o folder, or add --force to replace that sweep's files");
}

PlantSteps plant_steps_now() { return {plant_steps_taken(), plant_steps_skipped()}; }

void log_plant_steps(const std::string& command, PlantSteps since, double seconds) {
  const double steps = static_cast<double>(plant_steps_taken() - since.taken);
  const double skipped = static_cast<double>(plant_steps_skipped() - since.skipped);
  spdlog::info(
      "{}: {:.4g} plant steps in {:.1f} s, {:.1f}% of them skipped by the early exit; {:.3g} simulated per second",
      command, steps, seconds, steps > 0.0 ? 100.0 * skipped / steps : 0.0,
      (steps - skipped) / std::max(seconds, 1e-9));
}

std::vector<ExperimentDigest> run_whole_sweep(const SweepManifest& m, const std::filesystem::path& dir, RunContext ctx,
                                              const WholeSweepOptions& o) {
  const std::string& cmd = o.command;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) throw OutputError("cannot create the output folder " + dir.string());
  // one writer per folder: the whole list writes results
  std::optional<FolderLock> lock;
  if (o.lock) lock.emplace(dir, FolderLock::Mode::kExclusive, cmd);
  check_writable((dir / "index.json").string());
  // every result file must be writable before hours of work go into it
  for (const auto& e : m.experiments) check_writable((dir / (e.name + ".json")).string());
  // no stale results: another sweep's files would sit beside this one's index
  bool own_round = false;  // tune's previous round: said below, not warned about again by the manifest
  if (const auto old = other_sweep_in(dir, m)) {
    const std::string held = old->sweep.empty() ? std::string("a sweep") : "the sweep " + old->sweep;
    const bool own = !o.own_sweep.empty() && old->sweep == o.own_sweep;
    own_round = own;
    if (!o.replace_other && !own) throw other_sweep_error(cmd, dir, *old);
    std::vector<std::string> left;
    // tune's own earlier round (or a later one, when a tuning is run again): its job files stay,
    // since a later round may run those configurations again; its result files go
    SweepManifest keep = m;
    if (own)
      for (const auto& e : old->experiments)
        if (std::none_of(m.experiments.begin(), m.experiments.end(),
                         [&](const SweepExperiment& x) { return x.name == e.name; }))
          keep.experiments.push_back(e);
    const std::size_t removed = remove_sweep_files(dir, *old, keep, &left);
    if (own)
      spdlog::info("{}: replaced the results of its previous round ({} files; job files of its configurations kept)",
                   cmd, removed);
    else
      spdlog::warn("{}: --force: removed {} files of {} from {}", cmd, removed, held, dir.string());
    if (!left.empty()) {
      std::string list;
      for (std::size_t i = 0; i < left.size() && i < 20; ++i) list += (i ? ", " : "") + left[i];
      if (left.size() > 20) list += fmt::format(" and {} more", left.size() - 20);
      spdlog::warn("{}: left {} file{} that pgbench did not write or that changed since: {}", cmd, left.size(),
                   left.size() == 1 ? "" : "s", list);
    }
  }
  // the results may not overwrite a file that is not pgbench's: refused now, not after the run
  FolderFiles(dir).check_writable(sweep_output_names(m), cmd);
  LogObserver log;
  write_sweep_manifest(dir, m, own_round ? nullptr : &log);
  if (const auto n = remove_stale_temporaries(dir, std::chrono::seconds(60)))
    spdlog::info("{}: removed {} temporary files left by a killed run", cmd, n);

  const auto all = sweep_jobs(m.experiments);
  const auto todo = pending_jobs(m.experiments, all, dir, &log);
  std::int64_t episodes = 0;
  for (const auto& j : todo) episodes += m.experiments[j.experiment].config.protocol.episodes;
  if (todo.size() == all.size())
    spdlog::info("{}: {} experiments, {} jobs on {} thread{}", cmd, m.experiments.size(), all.size(), o.threads,
                 o.threads == 1 ? "" : "s");
  else
    spdlog::info("{}: {} experiments, {} jobs: {} to run, {} already done, on {} thread{}", cmd, m.experiments.size(),
                 all.size(), todo.size(), all.size() - todo.size(), o.threads, o.threads == 1 ? "" : "s");
  Progress progress(cmd, todo.size(), episodes);
  const std::atomic<bool>* stop = install_stop_handlers();
  const PlantSteps steps0 = plant_steps_now();
  std::vector<JobFailure> failures;
  const std::size_t finished =
      run_sweep_jobs(m.experiments, todo, dir, m.hash, ctx, o.threads, &progress, stop, &failures);
  progress.finish();
  if (finished + failures.size() < todo.size())
    throw Interrupted(fmt::format("{}: interrupted; {} of {} jobs finished and kept in {}; the same command resumes",
                                  cmd, finished, todo.size(), (dir / "jobs").string()));
  raise_job_failures(cmd, failures, finished, dir);
  log_plant_steps(cmd, steps0, progress.elapsed_s());
  // merge this folder's job files into the results
  const SweepJobFiles files = find_sweep_jobs(m, {dir}, &log);
  ctx.wall_time_s = progress.elapsed_s();
  if (todo.size() < all.size()) {
    // some jobs ran before, in another run: this run's time is not the sweep's, so the outputs
    // give what `pgbench merge` gives, the sum of the jobs' wall times as on one thread
    ctx.wall_time_s = files.seconds;
    ctx.threads = 1;
    ctx.summed_jobs = static_cast<int>(all.size());
  }
  auto out = write_sweep_outputs(
      dir, m,
      [&](std::size_t first, std::size_t count) { return load_sweep_experiments(m, files, first, count, o.threads); },
      sweep_output_batch(o.threads), ctx);
  spdlog::info("{}: wrote {} result files, index.json, summary.md, summary.csv and curves.csv.gz to {} ({:.1f} s)", cmd,
               m.experiments.size(), dir.string(), progress.elapsed_s());
  return out;
}

}  // namespace pgbench::cli
