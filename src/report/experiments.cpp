#include "report/experiments.hpp"

#include <filesystem>

#include "config/load.hpp"
#include "core/error.hpp"

namespace pgbench::report {
namespace fs = std::filesystem;

Experiments load_experiments(const std::string& dir, Json& index) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("cannot read " + dir + ": not a folder of sweep results");
  index = read_json_file((fs::path(dir) / "index.json").string());
  Experiments ex;
  for (const auto& e : index.at("experiments")) {
    Experiment x;
    x.name = e.at("name").get<std::string>();
    x.description = e.value("description", "");
    x.result = read_json_file((fs::path(dir) / e.at("file").get<std::string>()).string());
    for (const auto& p : x.result.at("curve")) {
      x.curve.episode.push_back(p.at("episode").get<double>());
      x.curve.mean.push_back(p.at("mean").get<double>());
      x.curve.lo.push_back(p.at("ci95").at(0).get<double>());
      x.curve.hi.push_back(p.at("ci95").at(1).get<double>());
    }
    const Json& s = x.result.at("summary");
    x.initial = s.at("initial").get<double>();
    x.best = s.at("best").get<double>();
    x.best_episode = s.at("best_episode").get<int>();
    x.final_cost = x.curve.mean.empty() ? 0.0 : x.curve.mean.back();
    for (const auto& r : x.result.at("runs")) x.diverged += r.at("status") == "diverged" ? 1 : 0;
    x.repeats = static_cast<int>(x.result.at("runs").size());
    ex[x.name] = std::move(x);
  }
  return ex;
}

}  // namespace pgbench::report
