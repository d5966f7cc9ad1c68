#include "report/experiments.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "io/sweep_index.hpp"

namespace pgbench::report {
namespace fs = std::filesystem;

Experiments load_experiments(const std::string& dir, Json& index) {
  SweepIndex ix = read_sweep_index(dir);
  Experiments ex;
  for (const auto& e : ix.experiments) {
    Experiment x;
    x.name = e.name;
    x.description = e.description;
    x.file = read_result_file((fs::path(dir) / e.file).string());
    for (const auto& p : x.file.curve) {
      x.curve.episode.push_back(p.episode);
      x.curve.mean.push_back(p.mean);
      x.curve.lo.push_back(p.ci95.lo);
      x.curve.hi.push_back(p.ci95.hi);
    }
    x.initial = x.file.summary.curve.initial;
    x.best = x.file.summary.curve.best;
    x.best_episode = x.file.summary.curve.best_episode;
    x.final_cost = x.curve.mean.empty() ? 0.0 : x.curve.mean.back();
    for (const auto& r : x.file.runs) x.diverged += r.run.diverged ? 1 : 0;
    x.repeats = static_cast<int>(x.file.runs.size());
    ex[x.name] = std::move(x);
  }
  index = std::move(ix.doc);
  return ex;
}

}  // namespace pgbench::report
