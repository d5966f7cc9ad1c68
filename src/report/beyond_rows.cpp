#include "report/beyond_rows.hpp"

#include <algorithm>
#include <cmath>

#include "config/load.hpp"

namespace pgbench::report {

Row make_row(const Experiment& x, bool tuning) {
  Row r;
  r.x = &x;
  r.config = echo_json(x.file.config);  // what ran, whatever the file's version
  const std::string& n = x.name;
  if (tuning)  // "snes-4.0" (a sweep file's), or "snes@4_0.3" (pgbench tune's)
    r.method = n.substr(0, n.find('@') != std::string::npos ? n.find('@') : n.rfind('-'));
  else
    r.method = n.size() > 6 && n.ends_with("-noisy") ? n.substr(0, n.size() - 6) : n;
  r.noise = r.config.at("plant").value("noise_level", 0.0);
  // the typed runs: a non-finite final cost (null in the file: a diverged LQR) is the worst there is
  for (const auto& run : x.file.runs) {
    const double c = run.run.eval_costs.back();
    r.finals.push_back(std::isfinite(c) ? c : -INFINITY);
  }
  return r;
}

std::string task_name(double noise) {
  return noise > 0.0 ? "noisy plant (noise level " + format_double(noise) + ")" : "noise-free plant";
}

std::vector<std::string> differing_keys(const std::vector<const Row*>& rows) {
  std::vector<const Json*> docs;
  for (const Row* r : rows) docs.push_back(&r->config);
  auto keys = differing_leaves(docs, "/");
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace pgbench::report
