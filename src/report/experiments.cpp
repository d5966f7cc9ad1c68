#include "report/experiments.hpp"

#include <algorithm>
#include <filesystem>

#include "core/error.hpp"
#include "io/checked_json.hpp"
#include "io/context.hpp"
#include "io/sweep_index.hpp"
#include "registry/registry.hpp"

namespace pgbench::report {
namespace fs = std::filesystem;

namespace {
Experiment experiment_of(const std::string& name, const std::string& description, ResultFile file) {
  Experiment x;
  x.name = name;
  x.description = description;
  x.file = std::move(file);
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
  // the report reads the runs and curve typed, above: their JSON, most of a result file's
  // memory, is not kept for every experiment of a sweep at once
  x.file.doc.erase("runs");
  x.file.doc.erase("curve");
  return x;
}
}  // namespace

Experiments load_experiments(const std::string& dir, Json& index) {
  SweepIndex ix = read_sweep_index(dir);
  Experiments ex;
  for (const auto& e : ix.experiments)
    ex[e.name] = experiment_of(e.name, e.description, read_result_file((fs::path(dir) / e.file).string()));
  index = std::move(ix.doc);
  return ex;
}

Experiments load_train_result(const std::string& file, Json& index) {
  const std::string name = fs::path(file).stem().string();
  Experiment x = experiment_of(name, "", read_result_file(file));
  // the page states where and how long it ran: a context with every key (an old file may lack some)
  check_context(JsonIn(x.file.doc, file).at("context"), true);
  const Config& c = x.file.config;
  Json e;
  e["name"] = name;
  e["file"] = fs::path(file).filename().string();
  e["method"] = c.estimator.method;
  e["updater"] = is_gradient_method(c) ? Json(c.updater.name) : Json();
  index = Json::object();
  index["context"] = x.file.doc.at("context");
  index["sweep"] = nullptr;
  index["experiments"] = Json::array({e});
  Experiments ex;
  ex[name] = std::move(x);
  return ex;
}

std::vector<Level> table_levels(const std::vector<double>& given, const std::vector<const Experiment*>& xs) {
  std::vector<Level> levels;
  for (const double l : given) levels.push_back(absolute_level(l));
  if (!levels.empty() || xs.empty()) return levels;
  levels = xs.front()->file.levels;
  for (const Experiment* x : xs) {
    const auto& own = x->file.levels;
    const bool same = own.size() == levels.size() &&
                      std::equal(own.begin(), own.end(), levels.begin(),
                                 [](auto& a, auto& b) { return a.name == b.name && a.value == b.value; });
    if (!same) return {};
  }
  return levels;
}

}  // namespace pgbench::report
