// The comparison's outputs: the text report (aligned tables, stdout) and its JSON (--json).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "compare/compare.hpp"
#include "core/file_kind.hpp"

namespace pgbench {
namespace {

std::string fmt(double x, int precision = 4) {
  if (std::isnan(x)) return "-";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.precision(precision);
  os << x;
  return os.str();
}

std::string pad(const std::string& s, std::size_t w) { return s.size() >= w ? s : s + std::string(w - s.size(), ' '); }

// Rows of cells as an aligned text table.
std::string table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (width.size() <= i) width.push_back(0);
      width[i] = std::max(width[i], r[i].size());
    }
  std::string out;
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t i = 0; i < r.size(); ++i)
      line += (i ? "  " : "") + (i + 1 < r.size() ? pad(r[i], width[i]) : r[i]);
    out += line + "\n";
  }
  return out;
}

}  // namespace

std::string format_compare_report(const CompareReport& r, const CompareOptions& o) {
  std::ostringstream os;
  os << "compare (" << r.mode << "): " << r.new_source << " against " << r.ref_source << "\n";
  for (const auto& n : r.only_new) os << "  not compared: " << n << " (only in " << r.new_source << ")\n";
  for (const auto& n : r.only_ref) os << "  not compared: " << n << " (only in " << r.ref_source << ")\n";
  for (const auto& e : r.experiments)
    for (const auto& d : e.config)
      if (d.allowed)
        os << "  config " << e.name << ": " << d.pointer << " differs as allowed: new " << json_text(d.new_value)
           << ", reference " << json_text(d.ref_value) << "\n";
  if (r.mode == "exact") {
    std::vector<std::vector<std::string>> rows{{"experiment", "values", "differing", "max |diff|", "verdict"}};
    for (const auto& e : r.experiments)
      rows.push_back({e.name, std::to_string(e.values_compared), std::to_string(e.values_differing),
                      fmt(e.max_abs_diff, 6), e.values_differing ? "DIFFERENT" : "same"});
    os << "\n" << table(rows);
    bool header = false;
    for (const auto& e : r.experiments) {
      if (e.listed.empty()) continue;
      if (!header)
        os << "\ndifferences (tolerance " << fmt(o.tolerance, 6) << "; at most " << o.max_listed
           << " listed per experiment):\n";
      header = true;
      for (const auto& d : e.listed)
        os << "  " << e.name << " " << d.pointer << ": new " << json_text(d.new_value) << ", reference "
           << json_text(d.ref_value) << (std::isfinite(d.abs_diff) ? " (|diff| " + fmt(d.abs_diff, 6) + ")" : "")
           << "\n";
    }
  } else {
    std::vector<std::vector<std::string>> rows{
        {"experiment", "metric", "n new/ref", "median new", "median ref", "mean diff",
         "CI " + fmt(100.0 * (r.tests.empty() ? 0.95 : r.tests[0].ci_level), 3) + "%", "p worse", "p better",
         "verdict"}};
    for (const auto& t : r.tests) {
      std::string n = std::to_string(t.new_values.size()) + "/" + std::to_string(t.ref_values.size());
      if (t.new_unreached || t.ref_unreached)
        n += " (unreached " + std::to_string(t.new_unreached) + "/" + std::to_string(t.ref_unreached) + ")";
      rows.push_back({t.experiment, t.metric, n, fmt(t.new_median), fmt(t.ref_median), fmt(t.mean_diff),
                      "[" + fmt(t.ci.lo) + ", " + fmt(t.ci.hi) + "]", fmt(t.p_worse_adj, 3), fmt(t.p_better_adj, 3),
                      t.verdict == "regression" ? "REGRESSION" : t.verdict});
    }
    os << "\n" << table(rows);
    std::size_t paired = 0;
    for (const auto& t : r.tests) paired += t.paired ? 1 : 0;
    const std::string rank = paired == r.tests.size() ? "one-sided Wilcoxon signed-rank, paired by seed"
                             : paired == 0            ? "one-sided Mann-Whitney U, unpaired"
                                                      : "one-sided Wilcoxon signed-rank where paired by seed (" +
                                                 std::to_string(paired) + " tests), Mann-Whitney U elsewhere";
    const std::string boot = paired == r.tests.size() ? "bootstrap CI of the mean paired difference"
                             : paired == 0
                                 ? "bootstrap CI of the difference of means, unpaired"
                                 : "bootstrap CI of the mean paired difference where paired (" +
                                       std::to_string(paired) + " tests), of the difference of means elsewhere";
    os << "\ntest: " << (o.test == "mwu" ? rank : boot) << ", alpha " << fmt(o.alpha) << ", correction " << o.correction
       << " over " << r.tests.size() << " tests, min effect " << fmt(o.min_effect) << "\n";
  }
  for (const auto& w : r.warnings) os << "warning: " << w << "\n";
  os << "result: " << (r.regression ? (r.mode == "exact" ? "DIFFERENT (regression)" : "REGRESSION") : "no regression");
  // a verdict on fewer experiments than the reference holds says so where it is read
  if (!r.only_ref.empty())
    os << " in the " << r.experiments.size() << " shared experiments; " << r.only_ref.size() << " of the reference's "
       << (r.only_ref.size() == 1 ? "was" : "were") << " not compared";
  os << "\n";
  return os.str();
}

Json compare_report_json(const CompareReport& r, const CompareOptions& o) {
  Json j = envelope(FileKind::kCompare);
  j["mode"] = r.mode;
  j["new"] = r.new_source;
  j["reference"] = r.ref_source;
  j["regression"] = r.regression;
  j["warnings"] = r.warnings;
  j["only_new"] = r.only_new;  // experiments listed, not compared
  j["only_reference"] = r.only_ref;
  Json ex = Json::array();
  for (const auto& e : r.experiments) {
    Json x;
    x["name"] = e.name;
    Json cfg = Json::array();
    for (const auto& d : e.config)
      cfg.push_back({{"pointer", d.pointer}, {"new", d.new_value}, {"reference", d.ref_value}});
    x["config_differences"] = cfg;
    if (r.mode == "exact") {
      x["values_compared"] = e.values_compared;
      x["values_differing"] = e.values_differing;
      x["max_abs_diff"] = e.max_abs_diff;
      Json l = Json::array();
      for (const auto& d : e.listed)
        l.push_back({{"pointer", d.pointer},
                     {"new", d.new_value},
                     {"reference", d.ref_value},
                     {"abs_diff", finite_or_null(d.abs_diff)}});
      x["differences"] = l;
    }
    ex.push_back(x);
  }
  j["experiments"] = ex;
  if (r.mode == "stat") {
    j["test"] = o.test;
    j["alpha"] = o.alpha;
    j["correction"] = o.correction;
    j["min_effect"] = o.min_effect;
    Json ts = Json::array();
    for (const auto& t : r.tests) {
      Json x;
      x["experiment"] = t.experiment;
      x["metric"] = t.metric;
      x["higher_is_better"] = t.higher_is_better;
      x["new"] = t.new_values;
      x["reference"] = t.ref_values;
      x["unreached"] = {t.new_unreached, t.ref_unreached};
      x["median"] = {finite_or_null(t.new_median), finite_or_null(t.ref_median)};
      x["mean_diff"] = finite_or_null(t.mean_diff);
      x["ci"] = {finite_or_null(t.ci.lo), finite_or_null(t.ci.hi)};
      x["ci_level"] = t.ci_level;
      x["paired"] = t.paired;
      if (t.paired) {
        x["test"] = o.test == "mwu" ? "wilcoxon" : "paired bootstrap";
        x["w_plus"] = t.wsr.w_plus;
        x["nonzero_pairs"] = t.wsr.n;
        x["exact"] = t.wsr.exact;
      } else {
        x["test"] = o.test == "mwu" ? "mann-whitney" : "bootstrap";
        x["u"] = t.mw.u;
        x["exact"] = t.mw.exact;
      }
      x["p_worse"] = t.p_worse;
      x["p_better"] = t.p_better;
      x["p_worse_adjusted"] = t.p_worse_adj;
      x["p_better_adjusted"] = t.p_better_adj;
      x["verdict"] = t.verdict;
      ts.push_back(x);
    }
    j["tests"] = ts;
  }
  return j;
}

}  // namespace pgbench
