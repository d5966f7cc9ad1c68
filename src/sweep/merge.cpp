// Merging: every job of a sweep gathered from the job files of one or more folders, exactly once.
#include <filesystem>
#include <optional>

#include "core/error.hpp"
#include "io/jobfile.hpp"
#include "runner/thread_pool.hpp"
#include "sweep/sweep.hpp"

namespace pgbench {
namespace fs = std::filesystem;

std::vector<TrainOutput> gather_sweep(const SweepManifest& m, const std::vector<fs::path>& dirs, double* job_seconds,
                                      int threads, Observer* observer) {
  std::vector<std::string> missing, duplicate;
  std::vector<std::vector<RunResult>> runs(m.experiments.size());
  double seconds = 0.0;
  for (const auto& job : sweep_jobs(m.experiments)) {
    std::vector<std::string> found_in;
    std::vector<std::string> reasons;
    std::optional<JobRecord> first;
    for (const auto& d : dirs) {
      std::string why;
      const fs::path p = job_file_path(d, m.experiments[job.experiment].name, job.repeat);
      auto rec = valid_job(p, job, m.experiments[job.experiment].config, why);
      if (!rec) {
        if (fs::exists(p)) reasons.push_back(p.string() + ": " + why);
        continue;
      }
      found_in.push_back(d.string());
      if (!first) first = std::move(rec);
    }
    if (observer)
      for (const auto& r : reasons) observer->warning("merge: job " + job.id + " not taken from " + r);
    if (found_in.empty()) {
      missing.push_back(std::to_string(job.index) + " " + job.id);
      continue;
    }
    if (found_in.size() > 1) {
      std::string where;
      for (const auto& f : found_in) where += (where.empty() ? "" : ", ") + f;
      duplicate.push_back(std::to_string(job.index) + " " + job.id + " (in " + where + ")");
    }
    seconds += first->wall_time_s;
    runs[job.experiment].push_back(std::move(first->run));
  }
  if (!missing.empty() || !duplicate.empty()) {
    std::string msg = "merge: the job files do not form sweep " + m.hash + " exactly once:";
    for (const auto& x : missing) msg += "\n  missing   " + x;
    for (const auto& x : duplicate) msg += "\n  duplicate " + x;
    msg += "\n" + std::to_string(missing.size()) + " missing, " + std::to_string(duplicate.size()) + " duplicate";
    throw ConfigError(msg);
  }
  if (job_seconds) *job_seconds = seconds;
  std::vector<TrainOutput> out(m.experiments.size());
  parallel_for(m.experiments.size(), threads,
               [&](std::size_t e) { out[e] = aggregate_runs(m.experiments[e].config, std::move(runs[e])); });
  return out;
}

}  // namespace pgbench
