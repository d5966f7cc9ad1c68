#include "experiment/train.hpp"

#include <algorithm>
#include <cstdio>

#include "registry/registry.hpp"
#include "runner/thread_pool.hpp"

namespace pgbench {

int diverged_count(const TrainOutput& out) {
  return static_cast<int>(
      std::count_if(out.runs.begin(), out.runs.end(), [](const RunResult& r) { return r.diverged && !r.failed(); }));
}

std::vector<Level> summary_levels(const Config& cfg) { return summary_levels(cfg, *make_plant(cfg)); }

std::vector<Level> summary_levels(const Config& cfg, const Plant& plant) {
  if (cfg.protocol.levels.empty()) return plant.levels(cfg.protocol.test_steps);
  std::vector<Level> v;
  for (const double l : cfg.protocol.levels) v.push_back(absolute_level(l));
  return v;
}

TrainOutput aggregate_runs(const Config& cfg, std::vector<RunResult> runs) {
  TrainOutput out;
  out.runs = std::move(runs);
  std::vector<std::vector<double>> values;
  values.reserve(out.runs.size());
  for (const auto& r : out.runs)
    if (!r.failed()) values.push_back(r.eval_costs);
  out.curve = curve_statistics(evaluation_points(cfg.protocol), values, cfg.protocol.seed);
  out.summary = summarize(out.curve, summary_levels(cfg));
  return out;
}

TrainOutput train(const Config& cfg, int threads, Observer* observer, const std::atomic<bool>* stop) {
  const auto n = static_cast<std::size_t>(cfg.protocol.repeats);
  std::vector<RunResult> runs(n);
  std::atomic<std::size_t> finished{0};
  // repeats step together in groups (which keeps the plant's lanes full); the results do not
  // depend on the grouping
  const auto groups = make_groups(n, threads);
  const MethodLog log = [observer](int repeat, const std::string& line) {
    if (observer) observer->method_log(repeat, line);
  };
  parallel_for(
      groups.size(), threads,
      [&](std::size_t g) {
        std::vector<int> repeats;
        for (std::size_t i : groups[g]) repeats.push_back(static_cast<int>(i));
        auto results = run_learning_group(cfg, repeats, observer ? &observer->episodes() : nullptr, stop, &log);
        for (std::size_t k = 0; k < groups[g].size(); ++k) {
          const std::size_t i = groups[g][k];
          runs[i] = std::move(results[k]);
          if (runs[i].stopped) continue;
          finished.fetch_add(1);
          if (!observer) continue;
          observer->job_done();
          if (runs[i].failed()) continue;  // said once, at the end (cli: raise_failures)
          char line[160];
          std::snprintf(line, sizeof line, "repeat %zu done: initial %.1f, final %.1f%s", i, runs[i].eval_costs.front(),
                        runs[i].eval_costs.back(), runs[i].diverged ? " (diverged)" : "");
          observer->done(line);
        }
      },
      [&] {
        if (observer) observer->tick();
      },
      250, stop);
  if (finished.load() < n) return {};  // stopped: no partial result
  return aggregate_runs(cfg, std::move(runs));
}

}  // namespace pgbench
