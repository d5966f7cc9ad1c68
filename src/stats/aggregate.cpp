#include "stats/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/rng.hpp"

namespace pgbench {

namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

void check_tasks(const TaskScores& tasks) {
  require(!tasks.empty() && std::none_of(tasks.begin(), tasks.end(), [](const auto& t) { return t.empty(); }),
          "aggregate: at least one task, every task with at least one run");
}

void check_pair(const TaskScores& x, const TaskScores& y) {
  check_tasks(x);
  check_tasks(y);
  require(x.size() == y.size(), "probability_of_improvement: x and y need the same number of tasks");
}

// The IQM of v, reordering v: two selections put the order statistics k .. n - k - 1 into
// v[k .. n - k) (the same multiset a full sort would put there, in linear time).
double iqm_in_place(std::vector<double>& v) {
  const std::size_t k = v.size() / 4, hi = v.size() - k;  // scipy: lowercut = int(0.25 * n)
  if (k > 0) {
    const auto at = [&v](std::size_t i) { return v.begin() + static_cast<std::ptrdiff_t>(i); };
    std::nth_element(v.begin(), at(k), v.end());  // v[0 .. k) <= v[k] <= v[k .. n)
    std::nth_element(at(k), at(hi), v.end());     // v[k .. hi) <= v[hi] <= v[hi .. n)
  }
  return mean(std::span<const double>(v).subspan(k, hi - k));
}

void flatten(const TaskScores& tasks, std::vector<double>& out) {
  out.clear();
  for (const auto& t : tasks) out.insert(out.end(), t.begin(), t.end());
}

// P(x > y) of one task: pairs with x_i > y_j, ties counted 1/2, over all n m pairs (exact sums).
double task_improvement(std::span<const double> x, std::span<const double> y) {
  double s = 0.0;
  for (double a : x)
    for (double b : y) s += a > b ? 1.0 : (a == b ? 0.5 : 0.0);
  return s / (static_cast<double>(x.size()) * static_cast<double>(y.size()));
}

// Percentile interval of `resamples` values of draw(), drawn in order.
template <class Draw>
Interval bootstrap_interval(double level, int resamples, Draw draw) {
  require(level > 0.0 && level < 1.0 && resamples >= 1, "aggregate: bootstrap needs 0 < level < 1, resamples >= 1");
  std::vector<double> values(static_cast<std::size_t>(resamples));
  for (auto& v : values) v = draw();
  return percentile_interval(std::move(values), level);
}

}  // namespace

double interquartile_mean(std::span<const double> x) {
  require(!x.empty(), "interquartile_mean: empty sample");
  std::vector<double> v(x.begin(), x.end());
  return iqm_in_place(v);
}

double interquartile_mean(const TaskScores& tasks) {
  check_tasks(tasks);
  std::vector<double> pooled;
  flatten(tasks, pooled);
  return iqm_in_place(pooled);
}

void stratified_resample(const TaskScores& tasks, Rng& rng, TaskScores& out) {
  check_tasks(tasks);
  out.resize(tasks.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const auto& runs = tasks[t];
    out[t].resize(runs.size());
    for (auto& v : out[t]) v = runs[rng.below(runs.size())];
  }
}

Interval iqm_stratified_bootstrap_ci(const TaskScores& tasks, double level, int resamples, std::uint64_t seed) {
  check_tasks(tasks);
  Rng rng(seed);
  TaskScores resample;
  std::vector<double> pooled;
  return bootstrap_interval(level, resamples, [&] {
    stratified_resample(tasks, rng, resample);
    flatten(resample, pooled);
    return iqm_in_place(pooled);
  });
}

double probability_of_improvement(const TaskScores& x, const TaskScores& y) {
  check_pair(x, y);
  double s = 0.0;
  for (std::size_t t = 0; t < x.size(); ++t) s += task_improvement(x[t], y[t]);
  return s / static_cast<double>(x.size());
}

Interval probability_of_improvement_ci(const TaskScores& x, const TaskScores& y, double level, int resamples,
                                       std::uint64_t seed) {
  check_pair(x, y);
  Rng rng(seed);
  TaskScores rx, ry;
  return bootstrap_interval(level, resamples, [&] {
    stratified_resample(x, rng, rx);
    stratified_resample(y, rng, ry);
    return probability_of_improvement(rx, ry);
  });
}

std::vector<double> performance_profile(const TaskScores& tasks, std::span<const double> taus) {
  check_tasks(tasks);
  std::vector<double> profile;
  profile.reserve(taus.size());
  for (double tau : taus) {
    double s = 0.0;
    for (const auto& t : tasks)
      s += static_cast<double>(std::count_if(t.begin(), t.end(), [tau](double v) { return v > tau; })) /
           static_cast<double>(t.size());
    profile.push_back(s / static_cast<double>(tasks.size()));
  }
  return profile;
}

std::vector<double> profile_thresholds(double lo, double hi, int n) {
  require(n >= 0, "profile_thresholds: negative count");
  std::vector<double> taus(static_cast<std::size_t>(n));
  const double step = n > 1 ? (hi - lo) / static_cast<double>(n - 1) : 0.0;
  for (std::size_t k = 0; k < taus.size(); ++k) taus[k] = lo + static_cast<double>(k) * step;
  if (n > 1) taus.back() = hi;  // exactly, whatever the rounding of the steps
  return taus;
}

std::vector<double> expected_best_of(std::span<const double> scores, int max_n) {
  if (scores.empty()) throw std::invalid_argument("expected_best_of: no scores");
  std::vector<double> v(scores.begin(), scores.end());
  std::sort(v.begin(), v.end());
  const double n_total = static_cast<double>(v.size());
  std::vector<double> out;
  for (int n = 1; n <= max_n; ++n) {
    double e = 0.0;
    for (std::size_t i = 1; i <= v.size(); ++i)
      e += v[i - 1] *
           (std::pow(static_cast<double>(i) / n_total, n) - std::pow(static_cast<double>(i - 1) / n_total, n));
    out.push_back(e);
  }
  return out;
}

TuningScore tuning_score(std::span<const double> finals, int diverged) {
  std::vector<double> f;
  for (const double c : finals) f.push_back(std::isfinite(c) ? c : -INFINITY);
  const double iqm = f.empty() ? -INFINITY : interquartile_mean(f);
  return {diverged, std::isnan(iqm) ? -INFINITY : iqm};
}

bool ranks_above(const TuningScore& a, const TuningScore& b) {
  if (a.diverged != b.diverged) return a.diverged < b.diverged;
  return a.iqm_final > b.iqm_final;
}

}  // namespace pgbench
