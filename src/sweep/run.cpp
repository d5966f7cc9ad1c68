// Running a sweep's jobs on the pool: each finished job written as its job file, or all in memory.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <mutex>

#include "core/error.hpp"
#include "io/jobfile.hpp"
#include "io/output.hpp"
#include "runner/thread_pool.hpp"
#include "sweep/sweep.hpp"

namespace pgbench {
namespace fs = std::filesystem;

std::size_t run_sweep_jobs(const std::vector<SweepExperiment>& experiments, const std::vector<SweepJob>& jobs,
                           const fs::path& dir, const std::string& sweep_hash, const RunContext& ctx, int threads,
                           Observer* observer, const std::atomic<bool>* stop, std::vector<JobFailure>* failures) {
  std::atomic<std::size_t> finished{0};
  std::mutex failed_mutex;
  std::vector<std::pair<std::size_t, JobFailure>> failed;       // (job index, failure)
  std::vector<std::atomic<int>> remaining(experiments.size());  // of this call's jobs
  for (const auto& job : jobs) remaining[job.experiment].fetch_add(1);
  // the repeats of one experiment step together in groups (which keeps the plant's lanes
  // full); results do not depend on the grouping, so each job file is what the job gives alone
  const auto groups = group_jobs(jobs, threads);
  parallel_for(
      groups.size(), threads,
      [&](std::size_t g) {
        const SweepExperiment& ex = experiments[jobs[groups[g].front()].experiment];
        std::vector<int> repeats;
        for (std::size_t j : groups[g]) repeats.push_back(jobs[j].repeat);
        const auto t0 = std::chrono::steady_clock::now();
        const MethodLog log = [observer, &ex](int repeat, const std::string& line) {
          if (observer) observer->method_log(repeat, ex.name + ": " + line);
        };
        auto results = run_learning_group(ex.config, repeats, observer ? &observer->episodes() : nullptr, stop, &log);
        // a group's wall time, shared among its jobs
        const double share = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                             static_cast<double>(groups[g].size());
        for (std::size_t k = 0; k < groups[g].size(); ++k) {
          const SweepJob& job = jobs[groups[g][k]];
          JobRecord rec;
          rec.run = std::move(results[k]);
          if (rec.run.stopped) return;  // cut short: not a result
          if (rec.run.failed()) {       // no job file: a resume runs it again
            if (observer) observer->job_done();
            const std::lock_guard<std::mutex> lock(failed_mutex);
            failed.emplace_back(groups[g][k], JobFailure{job.id, rec.run.fault});
            continue;
          }
          rec.wall_time_s = share;
          rec.id = job.id;
          rec.experiment = ex.name;
          rec.repeat = job.repeat;
          rec.config_hash = job.hash;
          rec.sweep_hash = sweep_hash;
          const fs::path p = job_file_path(dir, ex.name, job.repeat);
          std::error_code ec;
          fs::create_directories(p.parent_path(), ec);
          if (ec) throw OutputError("cannot create " + p.parent_path().string() + ": " + ec.message());
          write_output(p.string(), job_file_text(rec, ctx));
          finished.fetch_add(1);
          if (observer) observer->job_done();
          if (remaining[job.experiment].fetch_sub(1) == 1 && observer) observer->done("sweep: " + ex.name + " done");
        }
      },
      [&] {
        if (observer) observer->tick();
      },
      250, stop);
  std::sort(failed.begin(), failed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (failures)
    for (auto& f : failed) failures->push_back(std::move(f.second));
  return finished.load();
}

std::vector<TrainOutput> run_sweep_in_memory(const std::vector<SweepExperiment>& experiments, int threads,
                                             std::size_t group_size) {
  const auto jobs = sweep_jobs(experiments);
  std::vector<std::vector<RunResult>> runs(experiments.size());
  for (std::size_t e = 0; e < experiments.size(); ++e)
    runs[e].resize(static_cast<std::size_t>(experiments[e].config.protocol.repeats));
  const auto groups = group_jobs(jobs, threads, group_size);
  parallel_for(groups.size(), threads, [&](std::size_t g) {
    const std::size_t e = jobs[groups[g].front()].experiment;
    std::vector<int> repeats;
    for (std::size_t j : groups[g]) repeats.push_back(jobs[j].repeat);
    auto results = run_learning_group(experiments[e].config, repeats);
    for (std::size_t k = 0; k < repeats.size(); ++k)
      runs[e][static_cast<std::size_t>(repeats[k])] = std::move(results[k]);
  });
  for (std::size_t e = 0; e < experiments.size(); ++e)
    for (const auto& r : runs[e])
      if (r.failed())
        throw MethodFailed(experiments[e].name + " repeat " + std::to_string(r.repeat) + " failed: " + r.fault.message,
                           r.fault.exit_code());
  std::vector<TrainOutput> out(experiments.size());
  parallel_for(experiments.size(), threads,
               [&](std::size_t e) { out[e] = aggregate_runs(experiments[e].config, std::move(runs[e])); });
  return out;
}

}  // namespace pgbench
