#include "io/tune_picks.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <set>

#include "config/load.hpp"
#include "core/error.hpp"
#include "io/envelope.hpp"
#include "io/sweep_index.hpp"

namespace pgbench {
namespace {

constexpr const char* kEdgeNames[] = {"interior", "bound", "cap"};

// a grid's values: positive, finite, strictly ascending
void check_grid(const JsonIn& at, const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || v[i] <= 0.0) at[i].fail("expected a positive number (a log grid)");
    if (i > 0 && !(v[i] > v[i - 1])) at[i].fail("expected the values in ascending order, each once");
  }
}

std::vector<double> numbers(const JsonIn& at, std::size_t min_size) {
  const std::size_t n = at.array();
  if (n < min_size) at.fail("expected at least " + std::to_string(min_size) + " values");
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(at[i].number());
  return v;
}

std::string value_text(bool integer, double v) {
  return integer ? std::to_string(static_cast<long long>(v)) : format_double(v);
}

}  // namespace

const char* key_edge_name(KeyEdge e) { return kEdgeNames[static_cast<int>(e)]; }

// a key of a tune file or a picks file: key, values, bounds (and, in a picks file, where it
// stopped)
TuneKey read_tune_key(const JsonIn& at, bool picks) {
  if (picks)
    at.object({"key", "values", "integer", "bounds", "tied", "extended_low", "extended_high", "edge"});
  else
    at.object({"key", "values", "bounds", "tied"});
  TuneKey k;
  k.key = at.at("key").string();
  if (k.key.empty()) at.at("key").fail("expected a config key, e.g. updater.lr");
  const JsonIn values = at.at("values");
  k.values = numbers(values, 1);
  check_grid(values, k.values);
  const JsonIn bounds = at.at("bounds");
  bounds.array(2);
  k.lo = bounds[0].number();
  k.hi = bounds[1].number();
  if (!(k.lo > 0.0) || !(k.lo <= k.values.front()) || !(k.values.back() <= k.hi))
    bounds.fail("expected [lo, hi] with 0 < lo <= the first value and the last value <= hi");
  if (const auto tied = at.find("tied")) {
    if (!tied->json().is_object()) tied->fail("expected an object of key: factor");
    for (auto it = tied->json().begin(); it != tied->json().end(); ++it) {
      const double f = tied->at(it.key()).number();
      if (!(f > 0.0)) tied->at(it.key()).fail("expected a positive factor");
      if (it.key() == k.key) tied->at(it.key()).fail("a key tied to itself");
      k.tied.emplace_back(it.key(), f);
    }
  }
  if (picks) {
    k.integer = at.at("integer").boolean();
    const int most = static_cast<int>(k.values.size()) - 1;
    k.extended_low = at.at("extended_low").int_in(0, most);
    k.extended_high = at.at("extended_high").int_in(0, most - k.extended_low);
    const std::string e = at.at("edge").string_in({"interior", "bound", "cap"});
    for (int i = 0; i < 3; ++i)
      if (e == kEdgeNames[i]) k.edge = static_cast<KeyEdge>(i);
  } else {
    k.integer = true;
    for (std::size_t i = 0; i < k.values.size(); ++i) k.integer = k.integer && values[i].json().is_number_integer();
  }
  if (k.integer)
    for (std::size_t i = 0; i < k.values.size(); ++i)
      if (k.values[i] != std::round(k.values[i]) || k.values[i] > 1e9) values[i].fail("expected a whole number");
  return k;
}

// a method's name: the prefix of its experiments' names
void check_tune_method_name(const JsonIn& at, const std::string& name) {
  if (name.empty() || name.find('@') != std::string::npos)
    at.fail("expected a non-empty name without '@' (its experiments are named <name>@<values>)");
  if (const std::string why = experiment_name_problem(name + "@1"); !why.empty()) at.fail(why);
}

std::size_t grid_size(const std::vector<TuneKey>& keys) {
  std::size_t n = 1;
  for (const auto& k : keys) n *= k.values.size();
  return n;
}

Json tune_value_json(const TuneKey& k, double v) {
  if (k.integer) return Json(static_cast<long long>(v));
  return Json(v);
}

std::string tune_experiment_name(const std::string& method, const std::vector<TuneKey>& keys,
                                 const std::vector<double>& values) {
  std::string s = method + "@";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? "_" : "") + value_text(keys.at(i).integer, values[i]);
  return s;
}

Json to_json(const TunePicks& p) {
  Json methods = Json::array();
  for (const auto& m : p.methods) {
    Json keys = Json::array();
    for (const auto& k : m.keys) {
      Json values = Json::array();
      for (const double v : k.values) values.push_back(tune_value_json(k, v));
      Json tied = Json::object();
      for (const auto& [t, f] : k.tied) tied[t] = f;
      keys.push_back({{"key", k.key},
                      {"values", values},
                      {"tied", tied},
                      {"integer", k.integer},
                      {"bounds", {tune_value_json(k, k.lo), tune_value_json(k, k.hi)}},
                      {"extended_low", k.extended_low},
                      {"extended_high", k.extended_high},
                      {"edge", key_edge_name(k.edge)}});
    }
    Json values = Json::array();
    for (std::size_t i = 0; i < m.pick.values.size(); ++i)
      values.push_back(tune_value_json(m.keys.at(i), m.pick.values[i]));
    methods.push_back({{"name", m.name},
                       {"preset", m.preset},
                       {"configurations", m.configurations},
                       {"keys", keys},
                       {"pick",
                        {{"experiment", m.pick.experiment},
                         {"values", values},
                         {"iqm_final", std::isfinite(m.pick.iqm_final) ? Json(m.pick.iqm_final) : Json(nullptr)},
                         {"diverged", m.pick.diverged}}}});
  }
  Json j = envelope(FileKind::kTunePicks);
  j["spec"] = p.spec;
  j["description"] = p.description;
  j["configurations"] = p.configurations;
  j["max_extensions"] = p.max_extensions;
  j["methods"] = methods;
  return j;
}

TunePicks parse_tune_picks(const Json& doc, const std::string& source) {
  const JsonIn root(doc, source);
  if (read_envelope(root, FileKind::kTunePicks, {{kTunePicksFormatV2, 2}}) == 0)
    root.fail("not a tuning's picks.json (no kind \"tune-picks\")");
  root.object(
      {"kind", "schema_version", "format", "spec", "description", "configurations", "max_extensions", "methods"});
  TunePicks p;
  p.spec = root.at("spec").string();
  p.description = root.at("description").string();
  p.configurations = root.at("configurations").int_in(1, 10000);
  p.max_extensions = root.at("max_extensions").int_in(0, 20);
  const JsonIn methods = root.at("methods");
  const std::size_t n = methods.array();
  std::set<std::string> names;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonIn at = methods[i];
    at.object({"name", "preset", "configurations", "keys", "pick"});
    TunePicks::Method m;
    m.name = at.at("name").string();
    check_tune_method_name(at.at("name"), m.name);
    if (!names.insert(m.name).second) at.at("name").fail("a second method of this name");
    m.preset = at.at("preset").string();
    const JsonIn keys = at.at("keys");
    const std::size_t nk = keys.array();
    if (nk == 0 || nk > static_cast<std::size_t>(kMaxTuneKeys))
      keys.fail("expected 1 to " + std::to_string(kMaxTuneKeys) + " keys");
    for (std::size_t j = 0; j < nk; ++j) m.keys.push_back(read_tune_key(keys[j], true));
    m.configurations = at.at("configurations").int_in(1, 1000000);
    if (static_cast<std::size_t>(m.configurations) != grid_size(m.keys))
      at.at("configurations").fail("is not the size of the keys' grid, " + std::to_string(grid_size(m.keys)));
    const JsonIn pick = at.at("pick");
    pick.object({"experiment", "values", "iqm_final", "diverged"});
    const JsonIn values = pick.at("values");
    values.array(nk);
    for (std::size_t j = 0; j < nk; ++j) {
      const double v = values[j].number();
      if (std::find(m.keys[j].values.begin(), m.keys[j].values.end(), v) == m.keys[j].values.end())
        values[j].fail("is not a value of the key's grid");
      m.pick.values.push_back(v);
    }
    const double iqm = pick.at("iqm_final").number_or_null();
    m.pick.iqm_final = std::isnan(iqm) ? -INFINITY : iqm;
    m.pick.diverged = pick.at("diverged").int_in(0, INT_MAX);
    m.pick.experiment = pick.at("experiment").string();
    const std::string name = tune_experiment_name(m.name, m.keys, m.pick.values);
    if (m.pick.experiment != name) pick.at("experiment").fail("is not the name of the picked values, " + name);
    p.methods.push_back(std::move(m));
  }
  return p;
}

TunePicks read_tune_picks(const std::string& path) { return parse_tune_picks(read_json_file(path), path); }

}  // namespace pgbench
