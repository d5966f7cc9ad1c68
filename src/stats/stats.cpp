#include "stats/stats.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "core/json.hpp"
#include "core/rng.hpp"

namespace pgbench {

double mean(std::span<const double> x) {
  if (x.empty()) return 0.0;
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double stddev(std::span<const double> x) {
  if (x.size() < 2) return 0.0;
  const double m = mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

double resampled_mean(std::span<const double> x, Rng& rng) {
  double s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) s += x[rng.below(x.size())];
  return s / static_cast<double>(x.size());
}

Interval percentile_interval(std::vector<double> values, double level) {
  if (values.empty()) return {};
  // linear interpolation between order statistics i and i + 1, found by selection (the same
  // values a full sort would put there, in linear instead of n log n time)
  auto quantile = [&values](double q) {
    const double pos = q * static_cast<double>(values.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(pos));
    const std::size_t j = std::min(i + 1, values.size() - 1);
    const auto at = [&values](std::size_t k) { return values.begin() + static_cast<std::ptrdiff_t>(k); };
    std::nth_element(values.begin(), at(i), values.end());
    const double vi = values[i];
    const double vj = j == i ? vi : *std::min_element(at(j), values.end());
    const double frac = pos - static_cast<double>(i);
    // equal neighbours or an exact order statistic need no interpolation (which would make NaN
    // of infinite values: inf - inf; a diverged run's gap is +inf); finite values are unchanged
    if (vi == vj || frac == 0.0) return vi;
    return vi + frac * (vj - vi);
  };
  const double a = 0.5 * (1.0 - level);
  return {quantile(a), quantile(1.0 - a)};
}

Interval bootstrap_mean_ci(std::span<const double> x, double level, int resamples, std::uint64_t seed) {
  if (x.empty()) return {};
  if (x.size() == 1) return {x[0], x[0]};
  Rng rng(seed);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (auto& m : means) m = resampled_mean(x, rng);
  return percentile_interval(std::move(means), level);
}

std::vector<CurvePoint> curve_statistics(const std::vector<int>& episodes,
                                         const std::vector<std::vector<double>>& values, std::uint64_t seed) {
  std::vector<CurvePoint> curve;
  curve.reserve(episodes.size());
  std::vector<double> column;
  for (std::size_t p = 0; p < episodes.size(); ++p) {
    column.clear();
    for (const auto& run : values)
      if (p < run.size()) column.push_back(run[p]);
    CurvePoint c;
    c.episode = episodes[p];
    c.n = static_cast<int>(column.size());
    c.mean = mean(column);
    c.std = stddev(column);
    c.ci95 = bootstrap_mean_ci(column, 0.95, 2000, derive_seed(seed, {kStreamBootstrap, p}));
    curve.push_back(c);
  }
  return curve;
}

std::optional<int> first_reaching(const std::vector<CurvePoint>& curve, double level) {
  for (const auto& c : curve)
    if (c.mean >= level) return c.episode;
  return std::nullopt;
}

CurveSummary summarize(const std::vector<CurvePoint>& curve, const std::vector<Level>& levels) {
  CurveSummary s;
  for (const auto& l : levels) s.reached.push_back({l.name, l.value, first_reaching(curve, l.value)});
  if (curve.empty()) return s;
  s.initial = curve.front().mean;
  s.best = curve.front().mean;
  s.best_episode = curve.front().episode;
  for (const auto& c : curve)
    if (c.mean > s.best) {
      s.best = c.mean;
      s.best_episode = c.episode;
    }
  return s;
}

Level absolute_level(double value) { return {format_double(value), value}; }

std::optional<double> level_value(const std::string& name) {
  if (name.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(name.c_str(), &end);
  if (end != name.c_str() + name.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string level_names(const std::vector<Level>& levels) {
  std::string s;
  for (const auto& l : levels) s += (s.empty() ? "" : ", ") + l.name;
  return s.empty() ? "none" : s;
}

std::string level_header(const std::string& name) { return level_value(name) ? "> " + name : name; }

std::string level_name_problem(const std::string& name) {
  if (name.empty() || name.size() > 32) return "a level's name has 1 to 32 characters";
  for (const char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-' && c != '+' && c != '%')
      return "a level's name has only letters, digits and . _ - + %";
  return {};
}

}  // namespace pgbench
