#include "sweep/tune.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include "config/load.hpp"
#include "core/error.hpp"
#include "io/checked_json.hpp"
#include "stats/aggregate.hpp"

namespace pgbench {
namespace {

// a product of a factor and a grid value without the last bits of rounding (0.000949, not
// 0.0009490000000000001)
double twelve_digits(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", v);
  return std::strtod(b, nullptr);
}

// The value one log step beyond `edge`, the grid's first (down) or last (up) value, rounded as
// the key's values are. A grid whose step divides a decade (1, 3.16, 10: m = 2 steps a decade)
// is continued by its own values a decade away, so that it stays on the same round numbers
// (0.1 below 0.316, not 0.316 / 3.162 = 0.0999); another grid steps by its geometric ratio, to
// three significant digits (or to a whole number).
double step_from(const TuneKey& k, bool up) {
  const auto& v = k.values;
  const double step = log_step(k), edge = up ? v.back() : v.front();
  if (k.integer) {
    const double next = std::round(up ? edge * step : edge / step);
    return next != edge ? next : (up ? edge + 1.0 : edge - 1.0);
  }
  const double per_decade = 1.0 / std::log10(step);
  const double m = std::round(per_decade);
  if (m >= 1.0 && std::abs(per_decade - m) < 0.05 && v.size() >= static_cast<std::size_t>(m)) {
    const auto steps = static_cast<std::size_t>(m);
    return twelve_digits(up ? v[v.size() - steps] * 10.0 : v[steps - 1] / 10.0);
  }
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", up ? edge * step : edge / step);  // a grid people can read
  return std::strtod(b, nullptr);
}

}  // namespace

double log_step(const TuneKey& k) {
  if (k.values.size() < 2) return 1.0;
  return std::pow(k.values.back() / k.values.front(), 1.0 / static_cast<double>(k.values.size() - 1));
}

TuneSpec read_tune_spec(const std::string& path) {
  const Json doc = read_json_file(path);
  const JsonIn root(doc, path);
  root.object({"description", "configurations", "max_extensions", "base", "set", "methods"});
  TuneSpec s;
  s.source = path;
  if (const auto d = root.find("description")) s.description = d->string();
  s.configurations = root.at("configurations").int_in(1, 10000);
  if (const auto m = root.find("max_extensions")) s.max_extensions = m->int_in(0, 20);
  s.set = Json::object();
  if (const auto set = root.find("set")) {
    if (!set->json().is_object()) set->fail("expected an object of key: value overrides");
    s.set = set->json();
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  // a preset: a file name (beside the tune file) or an object
  const auto preset = [&](const JsonIn& at) {
    if (at.json().is_object()) return at.json();
    Json p = read_json_file((dir / at.string()).string());
    if (!p.is_object()) at.fail("the preset is not a JSON object");
    return p;
  };
  if (const auto base = root.find("base")) s.base = preset(*base);
  const JsonIn methods = root.at("methods");
  const std::size_t n = methods.array();
  if (n == 0) methods.fail("expected at least one method");
  std::set<std::string> names;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonIn at = methods[i];
    at.object({"name", "preset", "set", "keys"});
    TuneMethod m;
    m.name = at.at("name").string();
    check_tune_method_name(at.at("name"), m.name);
    if (!names.insert(m.name).second) at.at("name").fail("a second method of this name");
    m.preset = preset(at.at("preset"));
    m.preset_file = at.at("preset").json().is_string() ? at.at("preset").string() : std::string("(inline)");
    m.set = Json::object();
    if (const auto set = at.find("set")) {
      if (!set->json().is_object()) set->fail("expected an object of key: value overrides");
      m.set = set->json();
    }
    const JsonIn keys = at.at("keys");
    const std::size_t nk = keys.array();
    if (nk == 0 || nk > static_cast<std::size_t>(kMaxTuneKeys))
      keys.fail("expected 1 to " + std::to_string(kMaxTuneKeys) + " keys: the method's main settings");
    for (std::size_t j = 0; j < nk; ++j) {
      m.keys.push_back(read_tune_key(keys[j], false));
      const std::string& key = m.keys.back().key;
      std::vector<std::string> moved{key};
      for (const auto& [t, f] : m.keys.back().tied) moved.push_back(t);
      for (const auto& k : moved) {
        for (std::size_t q = 0; q < j; ++q) {
          if (m.keys[q].key == k) keys[j].fail("moves " + k + ", which another key of the method tunes");
          for (const auto& [t, f] : m.keys[q].tied)
            if (t == k) keys[j].fail("moves " + k + ", which another key of the method moves");
        }
        if (m.set.contains(k) || s.set.contains(k))
          keys[j].fail("moves " + k + ", which is also set to one value (the method's or the file's \"set\")");
      }
    }
    if (grid_size(m.keys) != static_cast<std::size_t>(s.configurations))
      keys.fail("the grid has " + std::to_string(grid_size(m.keys)) + " configurations, not the file's " +
                std::to_string(s.configurations) + " (every method gets the same number)");
    s.methods.push_back(std::move(m));
  }
  return s;
}

std::vector<std::vector<double>> grid_of(const TuneMethod& m) {
  std::vector<std::vector<double>> out{{}};
  for (const auto& k : m.keys) {
    std::vector<std::vector<double>> next;
    for (const auto& prefix : out)
      for (const double v : k.values) {
        next.push_back(prefix);
        next.back().push_back(v);
      }
    out = std::move(next);
  }
  return out;
}

std::string tune_experiment_name(const TuneMethod& m, const std::vector<double>& values) {
  return tune_experiment_name(m.name, m.keys, values);
}

Json tune_sweep_json(const TuneSpec& spec) {
  Json sweep = Json::object();
  sweep["description"] = "generated by pgbench tune from " + spec.source +
                         (spec.description.empty() ? std::string() : ": " + spec.description);
  if (!spec.base.is_null()) sweep["base"] = spec.base;
  sweep["set"] = spec.set;
  Json experiments = Json::array();
  for (const auto& m : spec.methods)
    for (const auto& values : grid_of(m)) {
      Json set = m.set;
      for (std::size_t i = 0; i < values.size(); ++i) {
        set[m.keys[i].key] = tune_value_json(m.keys[i], values[i]);
        for (const auto& [t, f] : m.keys[i].tied) set[t] = twelve_digits(f * values[i]);
      }
      experiments.push_back({{"name", tune_experiment_name(m, values)}, {"preset", m.preset}, {"set", set}});
    }
  sweep["experiments"] = experiments;
  return sweep;
}

std::vector<SweepExperiment> expand_tune(const TuneSpec& spec, const std::string& sweep_path) {
  const Json doc = tune_sweep_json(spec);
  auto ex = expand_sweep(sweep_path, "", {}, {}, {}, nullptr, &doc);
  check_experiment_names(ex);
  return ex;
}

bool method_grid_valid(const TuneSpec& spec, const TuneMethod& m, std::string* why) {
  TuneSpec one = spec;
  one.methods = {m};
  try {
    expand_tune(one, spec.source);
  } catch (const ConfigError& e) {
    if (why) *why = e.what();
    return false;
  }
  return true;
}

TunePick pick_of(const TuneMethod& m, const std::vector<SweepExperiment>& experiments,
                 const std::vector<ExperimentDigest>& outputs) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < experiments.size(); ++i) index[experiments[i].name] = i;
  TunePick best;
  bool first = true;
  for (const auto& values : grid_of(m)) {
    const std::string name = tune_experiment_name(m, values);
    const auto it = index.find(name);
    if (it == index.end() || it->second >= outputs.size())
      throw ConfigError("tune: the sweep has no experiment " + name);
    const ExperimentDigest& d = outputs[it->second];
    if (d.finals.size() != d.runs) throw ConfigError("tune: experiment " + name + " has a run without test costs");
    // tuning_score counts a non-finite final cost as the worst there is
    const TuningScore score = tuning_score(d.finals, d.diverged);
    if (first || ranks_above(score, {best.diverged, best.iqm_final}))
      best = {name, values, score.iqm_final, score.diverged};
    first = false;
  }
  return best;
}

bool extend_grids(TuneMethod& m, const TunePick& pick, int max_extensions,
                  const std::function<bool(const TuneMethod&)>& valid) {
  bool extended = false;
  for (std::size_t i = 0; i < m.keys.size(); ++i) {
    TuneKey& k = m.keys[i];
    k.edge = KeyEdge::kInterior;
    if (k.values.size() < 2) continue;  // one value: not tuned, so it has no edge
    const double v = pick.values.at(i);
    const bool low = v == k.values.front(), high = v == k.values.back();
    if (!low && !high) continue;
    int& done = low ? k.extended_low : k.extended_high;
    if (done >= max_extensions) {
      k.edge = KeyEdge::kCap;
      continue;
    }
    const double next = step_from(k, high);
    if (!(next >= k.lo && next <= k.hi) || next <= 0.0) {
      k.edge = KeyEdge::kBound;
      continue;
    }
    if (high)
      k.values.push_back(next);
    else
      k.values.insert(k.values.begin(), next);
    if (valid && !valid(m)) {  // a value the method refuses (a population whose generations
      // do not divide eval_every): the edge of what it accepts is a bound too
      if (high)
        k.values.pop_back();
      else
        k.values.erase(k.values.begin());
      k.edge = KeyEdge::kBound;
      continue;
    }
    ++done;
    extended = true;
  }
  return extended;
}

TunePicks tune_picks(const TuneSpec& spec, const std::vector<TunePick>& picks) {
  TunePicks p;
  p.spec = spec.source;
  p.description = spec.description;
  p.configurations = spec.configurations;
  p.max_extensions = spec.max_extensions;
  for (std::size_t i = 0; i < spec.methods.size(); ++i) {
    const TuneMethod& m = spec.methods[i];
    p.methods.push_back({m.name, m.preset_file, static_cast<int>(grid_size(m.keys)), m.keys, picks.at(i)});
  }
  return p;
}

}  // namespace pgbench
