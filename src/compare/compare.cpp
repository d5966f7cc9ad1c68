#include "compare/compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <regex>

#include "config/load.hpp"
#include "core/config_key.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "io/result_file.hpp"
#include "io/sweep_index.hpp"

namespace pgbench {
namespace {

std::string escape_token(const std::string& key) {
  std::string t;
  for (char c : key) {
    if (c == '~')
      t += "~0";
    else if (c == '/')
      t += "~1";
    else
      t += c;
  }
  return t;
}

// --- configs ---------------------------------------------------------------------------------

void flatten(const Json& j, const std::string& pointer, std::map<std::string, Json>& out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), pointer + "/" + escape_token(it.key()), out);
  } else {
    out[pointer] = j;  // arrays (e.g. gains) are compared as one value
  }
}

bool allowed(const std::string& pointer, const std::vector<std::string>& allow) {
  for (const auto& a : allow) {
    const std::string k = key_pointer(a);
    if (pointer == k || (pointer.size() > k.size() && pointer.compare(0, k.size(), k) == 0 && pointer[k.size()] == '/'))
      return true;
  }
  return false;
}

std::vector<ConfigDifference> config_differences(const Json& a, const Json& b, const std::vector<std::string>& allow) {
  std::map<std::string, Json> fa, fb;
  flatten(a, "", fa);
  flatten(b, "", fb);
  std::vector<ConfigDifference> d;
  for (const auto& [k, v] : fa) {
    const auto it = fb.find(k);
    const Json other = it == fb.end() ? Json() : it->second;
    if (it == fb.end() || v != other) d.push_back({k, v, other, allowed(k, allow)});
  }
  for (const auto& [k, v] : fb)
    if (!fa.count(k)) d.push_back({k, Json(), v, allowed(k, allow)});
  std::sort(d.begin(), d.end(), [](const auto& x, const auto& y) { return x.pointer < y.pointer; });
  return d;
}

// --- exact -----------------------------------------------------------------------------------

bool integral(const Json& j) { return j.is_number_integer() || j.is_number_unsigned(); }

// /runs/K/seed and /runs/K/seed_text: a repeat's seed, derived from protocol.seed alone
bool run_seed_key(const std::string& pointer, const std::string& key) {
  static const std::regex run(R"(^/runs/\d+$)");
  return (key == "seed" || key == "seed_text") && std::regex_match(pointer, run);
}

// the top-level keys that are not results: the provenance, the config (compared on its own) and
// the envelope (a file's kind and the version of its layout)
bool not_a_result(const std::string& key) {
  return key == "context" || key == "config" || key == "kind" || key == "schema_version" || key == "format";
}

void diff_values(const Json& a, const Json& b, const std::string& pointer, const CompareOptions& o,
                 ExperimentComparison& out, bool seed_allowed) {
  auto record = [&](double abs_diff) {
    ++out.values_differing;
    if (std::isfinite(abs_diff)) out.max_abs_diff = std::max(out.max_abs_diff, abs_diff);
    if (out.listed.size() < o.max_listed) out.listed.push_back({pointer.empty() ? "/" : pointer, a, b, abs_diff});
  };
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (pointer.empty() && not_a_result(it.key())) continue;
      if (seed_allowed && run_seed_key(pointer, it.key())) continue;
      const std::string p = pointer + "/" + escape_token(it.key());
      if (!b.contains(it.key())) {
        ++out.values_compared;
        out.values_differing++;
        if (out.listed.size() < o.max_listed) out.listed.push_back({p, it.value(), Json(), std::nan("")});
        continue;
      }
      diff_values(it.value(), b.at(it.key()), p, o, out, seed_allowed);
    }
    for (auto it = b.begin(); it != b.end(); ++it) {
      if (pointer.empty() && not_a_result(it.key())) continue;
      if (a.contains(it.key())) continue;
      ++out.values_compared;
      ++out.values_differing;
      if (out.listed.size() < o.max_listed)
        out.listed.push_back({pointer + "/" + escape_token(it.key()), Json(), it.value(), std::nan("")});
    }
    return;
  }
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) {
      ++out.values_compared;
      record(std::nan(""));
      return;
    }
    for (std::size_t i = 0; i < a.size(); ++i)
      diff_values(a[i], b[i], pointer + "/" + std::to_string(i), o, out, seed_allowed);
    return;
  }
  ++out.values_compared;
  if (a.is_number() && b.is_number()) {
    if (integral(a) && integral(b)) {
      if (a != b) record(std::fabs(a.get<double>() - b.get<double>()));
      return;
    }
    const double x = a.get<double>(), y = b.get<double>();
    const double d = std::fabs(x - y);
    if (!(d <= o.tolerance)) record(d);
    return;
  }
  if (a != b) record(std::nan(""));
}

// --- stat ------------------------------------------------------------------------------------

constexpr double kNoLevel = std::numeric_limits<double>::quiet_NaN();

// The level of a metric to_NAME: a level of the experiment's summary by name, else an absolute
// test return ("to_-600"); kNoLevel for best and final.
double metric_level(const ResultDoc& d, const std::string& metric) {
  if (metric.rfind("to_", 0) != 0) return kNoLevel;
  const std::string name = metric.substr(3);
  for (const auto& l : d.levels)
    if (l.name == name) return l.value;
  if (const auto v = level_value(name)) return *v;
  throw UsageError("--metric " + metric + ": " + name + " is not a level of " + d.name +
                   " (its levels: " + level_names(d.levels) + ") nor a test return");
}

// The metrics of one experiment: `metrics` with "levels" replaced by to_NAME for each of its levels.
std::vector<std::string> experiment_metrics(const std::vector<std::string>& metrics, const ResultDoc& d) {
  std::vector<std::string> v;
  for (const auto& m : metrics) {
    if (m != "levels") {
      v.push_back(m);
      continue;
    }
    for (const auto& l : d.levels) v.push_back("to_" + l.name);
  }
  return v;
}

struct Curve {
  std::vector<double> episodes, costs;
};

std::vector<Curve> run_curves(const ResultDoc& d) {
  std::vector<Curve> v;
  for (const auto& run : d.doc.at("runs")) {
    Curve c;
    const Json& curve = run.at("curve");
    for (const auto& e : curve.at("episode")) c.episodes.push_back(e.get<double>());
    // a cost written as null (non-finite) is the worst possible
    for (const auto& e : curve.at("cost"))
      c.costs.push_back(e.is_number() ? e.get<double>() : -std::numeric_limits<double>::infinity());
    if (c.episodes.size() != c.costs.size() || c.costs.empty())
      throw ConfigError(d.source + ": a run's curve has mismatched or empty episode/cost arrays");
    v.push_back(std::move(c));
  }
  return v;
}

// Per-repeat values of a metric. Level metrics of a repeat that never reaches the level count
// as one evaluation interval past the end of the run (a censored value, ranked last).
std::vector<double> metric_values(const ResultDoc& d, const std::string& metric, int& unreached) {
  const auto curves = run_curves(d);
  const Json& protocol = d.doc.at("config").at("protocol");
  const double beyond = protocol.at("episodes").get<double>() + protocol.at("eval_every").get<double>();
  const double level = metric_level(d, metric);
  std::vector<double> v;
  unreached = 0;
  for (const auto& c : curves) {
    if (metric == "best") {
      v.push_back(*std::max_element(c.costs.begin(), c.costs.end()));
    } else if (metric == "final") {
      v.push_back(c.costs.back());
    } else {
      double at = beyond;
      for (std::size_t i = 0; i < c.costs.size(); ++i)
        if (c.costs[i] >= level) {
          at = c.episodes[i];
          break;
        }
      if (at == beyond) ++unreached;
      v.push_back(at);
    }
  }
  return v;
}

// Both sides ran the same seeds, repeat by repeat: their repeats are pairs.
bool same_seeds(const ResultDoc& a, const ResultDoc& b) {
  const Json& ra = a.doc.at("runs");
  const Json& rb = b.doc.at("runs");
  if (ra.size() != rb.size() || ra.empty()) return false;
  for (std::size_t i = 0; i < ra.size(); ++i)
    if (!ra[i].contains("seed") || !rb[i].contains("seed") || ra[i].at("seed") != rb[i].at("seed")) return false;
  return true;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNoLevel;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string json_text(const Json& j) { return j.is_null() ? "(missing)" : compact_json(j); }

std::vector<std::pair<std::string, std::string>> compare_metrics() {
  return {{"best", "best test cost of each repeat's curve (higher is better)"},
          {"final", "test cost at the last evaluation (higher is better)"},
          {"levels",
           "to_NAME for each of the plant's levels (the cart-pole: to_-120 and to_-80; the LQR: "
           "to_gap_0.1 and to_gap_0.01)"},
          {"to_NAME",
           "first evaluation episode with test cost at or above the level NAME (lower is better): a "
           "level of the plant's, or any test return, e.g. to_-600 for the noisy plant"}};
}

CompareReport compare_results(const ResultSet& news, const ResultSet& refs, const CompareOptions& o) {
  CompareReport r;
  r.mode = o.mode;
  r.new_source = news.source;
  r.ref_source = refs.source;
  if (news.sweep != refs.sweep)
    throw UsageError("cannot compare a " + std::string(news.sweep ? "sweep" : "single run") + " (" + news.source +
                     ") with a " + (refs.sweep ? "sweep" : "single run") + " (" + refs.source + ")");
  // experiments are matched by name; every one must be on both sides
  std::vector<std::string> only_new, only_ref;
  for (const auto& e : news.experiments)
    if (std::none_of(refs.experiments.begin(), refs.experiments.end(), [&](const auto& x) { return x.name == e.name; }))
      only_new.push_back(e.name);
  for (const auto& e : refs.experiments)
    if (std::none_of(news.experiments.begin(), news.experiments.end(), [&](const auto& x) { return x.name == e.name; }))
      only_ref.push_back(e.name);
  if (only_new.size() == news.experiments.size())
    throw UsageError(news.source + " and " + refs.source + " share no experiment");
  r.only_new = only_new;
  r.only_ref = only_ref;
  // repeats are samples in stat mode, so the root seed may differ; exact values may not
  std::vector<std::string> allow = o.allow_diff;
  if (o.mode == "stat") allow.emplace_back("protocol.seed");
  const bool seed_allowed = allowed("/protocol/seed", allow);
  std::string refused;
  for (const auto& e : news.experiments) {
    const auto it =
        std::find_if(refs.experiments.begin(), refs.experiments.end(), [&](const auto& x) { return x.name == e.name; });
    if (it == refs.experiments.end()) continue;  // listed in only_new
    const auto& ref = *it;
    ExperimentComparison c;
    c.name = e.name;
    c.config = config_differences(e.config, ref.config, allow);
    for (const auto& d : c.config)
      if (!d.allowed && refused.size() < 2000)
        refused += std::string(refused.empty() ? "" : "; ") + e.name + " " + d.pointer + " (new " +
                   json_text(d.new_value) + ", reference " + json_text(d.ref_value) + ")";
    if (o.mode == "exact") {
      // a result of version 3 restates its curve and runs in summary.final and .diverged; one
      // of an earlier version does not: compared with it, they are no difference
      if (e.schema_version < 3 || ref.schema_version < 3) {
        Json a = e.doc, b = ref.doc;
        for (Json* d : {&a, &b})
          if (d->contains("summary") && d->at("summary").is_object())
            for (const char* k : {"final", "diverged"}) (*d)["summary"].erase(k);
        diff_values(a, b, "", o, c, seed_allowed);
      } else {
        diff_values(e.doc, ref.doc, "", o, c, seed_allowed);
      }
    }
    if (o.mode == "exact" && c.values_differing > 0) r.regression = true;
    if (o.mode == "stat") {
      for (const auto& m : experiment_metrics(o.metrics, e)) {
        MetricTest t;
        t.experiment = e.name;
        t.metric = m;
        t.higher_is_better = !std::isfinite(metric_level(e, m));
        t.new_values = metric_values(e, m, t.new_unreached);
        t.ref_values = metric_values(ref, m, t.ref_unreached);
        t.paired = o.paired && same_seeds(e, ref);
        r.tests.push_back(std::move(t));
      }
    }
    r.experiments.push_back(std::move(c));
  }
  if (!refused.empty())
    throw UsageError("the configs differ: " + refused + "; name each key that may differ with --allow-diff KEY");
  if (o.mode != "stat") return r;

  // stat: every (experiment, metric) test, then the family-wise adjustment and the verdicts
  std::size_t smallest = std::numeric_limits<std::size_t>::max();
  for (auto& t : r.tests) {
    smallest = std::min({smallest, t.new_values.size(), t.ref_values.size()});
    t.new_median = median(t.new_values);
    t.ref_median = median(t.ref_values);
    t.mean_diff = mean(t.new_values) - mean(t.ref_values);
    if (t.paired) {
      t.wsr = wilcoxon_signed_rank(t.new_values, t.ref_values);
      t.p_worse = t.higher_is_better ? t.wsr.p_less : t.wsr.p_greater;
      t.p_better = t.higher_is_better ? t.wsr.p_greater : t.wsr.p_less;
    } else {
      t.mw = mann_whitney(t.new_values, t.ref_values);
      t.p_worse = t.higher_is_better ? t.mw.p_less : t.mw.p_greater;
      t.p_better = t.higher_is_better ? t.mw.p_greater : t.mw.p_less;
    }
  }
  const std::size_t m = r.tests.size();
  std::vector<double> pw, pb;
  for (const auto& t : r.tests) {
    pw.push_back(t.p_worse);
    pb.push_back(t.p_better);
  }
  if (o.correction == "holm") {
    pw = holm_adjust(pw);
    pb = holm_adjust(pb);
  }
  // the bootstrap interval is two-sided at 1 - 2 alpha (a one-sided decision at alpha),
  // Bonferroni-corrected when a correction is asked for
  const double alpha_each = o.correction == "holm" && m > 0 ? o.alpha / static_cast<double>(m) : o.alpha;
  const double level = std::max(0.0, 1.0 - 2.0 * alpha_each);
  for (std::size_t i = 0; i < m; ++i) {
    MetricTest& t = r.tests[i];
    t.p_worse_adj = pw[i];
    t.p_better_adj = pb[i];
    t.ci_level = level;
    const bool finite =
        std::all_of(t.new_values.begin(), t.new_values.end(), [](double v) { return std::isfinite(v); }) &&
        std::all_of(t.ref_values.begin(), t.ref_values.end(), [](double v) { return std::isfinite(v); });
    const std::uint64_t stream = derive_seed(o.seed, {static_cast<std::uint64_t>(i)});
    t.ci = !finite    ? Interval{kNoLevel, kNoLevel}
           : t.paired ? bootstrap_paired_mean_difference_ci(t.new_values, t.ref_values, level, o.resamples, stream)
                      : bootstrap_mean_difference_ci(t.new_values, t.ref_values, level, o.resamples, stream);
    // worsening of the mean in metric units (positive = worse)
    const double worsening = t.higher_is_better ? -t.mean_diff : t.mean_diff;
    bool worse = false, better = false;
    if (o.test == "bootstrap") {
      // oriented interval of the improvement: entirely below 0 = worse, above 0 = better
      const double lo = t.higher_is_better ? t.ci.lo : -t.ci.hi, hi = t.higher_is_better ? t.ci.hi : -t.ci.lo;
      worse = finite && hi < 0.0;
      better = finite && lo > 0.0;
    } else {
      worse = t.p_worse_adj < o.alpha;
      better = t.p_better_adj < o.alpha;
    }
    if (worse && worsening >= o.min_effect) {
      t.verdict = "regression";
      r.regression = true;
    } else if (better) {
      t.verdict = "improvement";
    } else {
      t.verdict = "no change";
    }
  }
  if (smallest < 9)
    r.warnings.push_back("only " + std::to_string(smallest) +
                         " repeats on one side: with fewer than 9 the tests have little power, and a regression "
                         "can pass unnoticed; use protocol.repeats >= 9 (20 is the paper's)");
  return r;
}

}  // namespace pgbench
