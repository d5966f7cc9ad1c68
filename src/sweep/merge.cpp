// Merging: every job of a sweep gathered from the job files of one or more folders, exactly once,
// and read back one batch of experiments at a time.
#include <filesystem>
#include <optional>

#include "core/error.hpp"
#include "io/jobfile.hpp"
#include "runner/thread_pool.hpp"
#include "sweep/sweep.hpp"

namespace pgbench {
namespace fs = std::filesystem;

SweepJobFiles find_sweep_jobs(const SweepManifest& m, const std::vector<fs::path>& dirs, Observer* observer) {
  std::vector<std::string> missing, duplicate;
  SweepJobFiles files;
  files.experiments.resize(m.experiments.size());
  for (const auto& job : sweep_jobs(m.experiments)) {
    std::vector<fs::path> found_in;
    std::vector<std::string> reasons;
    for (const auto& d : dirs) {
      std::string why;
      const fs::path p = job_file_path(d, m.experiments[job.experiment].name, job.repeat);
      const auto rec = valid_job(p, job, m.experiments[job.experiment].config, why);
      if (!rec) {
        if (fs::exists(p)) reasons.push_back(p.string() + ": " + why);
        continue;
      }
      if (found_in.empty()) {
        files.seconds += rec->wall_time_s;
        files.experiments[job.experiment].emplace_back(job, p);
      }
      found_in.push_back(d);
    }
    if (observer)
      for (const auto& r : reasons) observer->warning("merge: job " + job.id + " not taken from " + r);
    if (found_in.empty()) {
      missing.push_back(std::to_string(job.index) + " " + job.id);
      continue;
    }
    if (found_in.size() > 1) {
      std::string where;
      for (const auto& f : found_in) where += (where.empty() ? "" : ", ") + f.string();
      duplicate.push_back(std::to_string(job.index) + " " + job.id + " (in " + where + ")");
    }
  }
  if (!missing.empty() || !duplicate.empty()) {
    std::string msg = "merge: the job files do not form sweep " + m.hash + " exactly once:";
    for (const auto& x : missing) msg += "\n  missing   " + x;
    for (const auto& x : duplicate) msg += "\n  duplicate " + x;
    msg += "\n" + std::to_string(missing.size()) + " missing, " + std::to_string(duplicate.size()) + " duplicate";
    throw ConfigError(msg);
  }
  return files;
}

std::vector<TrainOutput> load_sweep_experiments(const SweepManifest& m, const SweepJobFiles& files, std::size_t first,
                                                std::size_t count, int threads) {
  std::vector<TrainOutput> out(count);
  std::vector<std::string> errors(count);
  parallel_for(count, threads, [&](std::size_t k) {
    const std::size_t e = first + k;
    std::vector<RunResult> runs;
    for (const auto& [job, path] : files.experiments.at(e)) {
      std::string why;
      auto rec = valid_job(path, job, m.experiments[e].config, why);
      if (!rec) {
        errors[k] = path.string() + " changed while the sweep's results were written: " + why;
        return;
      }
      runs.push_back(std::move(rec->run));
    }
    out[k] = aggregate_runs(m.experiments[e].config, std::move(runs));
  });
  for (const auto& e : errors)
    if (!e.empty()) throw ConfigError("merge: " + e);
  return out;
}

}  // namespace pgbench
