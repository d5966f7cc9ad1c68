#include "stats/hypothesis.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/rng.hpp"

namespace pgbench {

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

namespace {

// counts[u]: arrangements of n x's and m y's with U = u (no ties), as doubles (C(100, 50) fits).
// Recurrence on the largest element: an x above all m y's adds m to U.
std::vector<double> exact_u_counts(std::size_t n, std::size_t m) {
  const std::size_t umax = n * m;
  // f[j][u] for the current i, rolling over i
  std::vector<std::vector<double>> f(m + 1, std::vector<double>(umax + 1, 0.0));
  for (std::size_t j = 0; j <= m; ++j) f[j][0] = 1.0;  // i = 0: U = 0 only
  for (std::size_t i = 1; i <= n; ++i) {
    std::vector<std::vector<double>> g(m + 1, std::vector<double>(umax + 1, 0.0));
    g[0][0] = 1.0;  // j = 0: U = 0 only
    for (std::size_t j = 1; j <= m; ++j)
      for (std::size_t u = 0; u <= i * j; ++u) g[j][u] = (u >= j ? f[j][u - j] : 0.0) + g[j - 1][u];
    f.swap(g);
  }
  return f[m];
}

}  // namespace

MannWhitney mann_whitney(std::span<const double> x, std::span<const double> y) {
  MannWhitney r;
  const std::size_t n = x.size(), m = y.size();
  if (n == 0 || m == 0) return r;
  // pooled ranks with mid-ranks for ties
  std::vector<std::pair<double, int>> pooled;
  pooled.reserve(n + m);
  for (double v : x) pooled.emplace_back(v, 0);
  for (double v : y) pooled.emplace_back(v, 1);
  std::sort(pooled.begin(), pooled.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const std::size_t total = n + m;
  double rank_sum_x = 0.0, tie_term = 0.0;
  bool ties = false;
  for (std::size_t i = 0; i < total;) {
    std::size_t j = i;
    while (j < total && pooled[j].first == pooled[i].first) ++j;
    const double mid = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    const auto t = static_cast<double>(j - i);
    if (j - i > 1) {
      ties = true;
      tie_term += t * t * t - t;
    }
    for (std::size_t k = i; k < j; ++k)
      if (pooled[k].second == 0) rank_sum_x += mid;
    i = j;
  }
  const auto dn = static_cast<double>(n), dm = static_cast<double>(m), dN = static_cast<double>(total);
  r.u = rank_sum_x - dn * (dn + 1.0) / 2.0;
  if (!ties && n <= kMannWhitneyExactMax && m <= kMannWhitneyExactMax) {
    const std::vector<double> c = exact_u_counts(n, m);
    const double all = std::accumulate(c.begin(), c.end(), 0.0);
    const auto u = static_cast<std::size_t>(std::llround(r.u));
    double ge = 0.0, le = 0.0;
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (k >= u) ge += c[k];
      if (k <= u) le += c[k];
    }
    r.p_greater = ge / all;
    r.p_less = le / all;
    r.exact = true;
  } else {
    const double mu = dn * dm / 2.0;
    const double var = dn * dm / 12.0 * ((dN + 1.0) - tie_term / (dN * (dN - 1.0)));
    if (var <= 0.0) {  // every value tied: no evidence either way
      r.p_greater = r.p_less = r.p_two_sided = 1.0;
      return r;
    }
    const double sd = std::sqrt(var);
    r.p_greater = 1.0 - normal_cdf((r.u - mu - 0.5) / sd);
    r.p_less = normal_cdf((r.u - mu + 0.5) / sd);
  }
  r.p_greater = std::min(1.0, r.p_greater);
  r.p_less = std::min(1.0, r.p_less);
  r.p_two_sided = std::min(1.0, 2.0 * std::min(r.p_greater, r.p_less));
  return r;
}

Interval bootstrap_mean_difference_ci(std::span<const double> x, std::span<const double> y, double level, int resamples,
                                      std::uint64_t seed) {
  if (x.empty() || y.empty() || resamples < 1) return {};
  Rng rng(seed);
  std::vector<double> d(static_cast<std::size_t>(resamples));
  for (auto& di : d) {
    const double mx = resampled_mean(x, rng);
    di = mx - resampled_mean(y, rng);
  }
  return percentile_interval(std::move(d), level);
}

SignedRank wilcoxon_signed_rank(std::span<const double> x, std::span<const double> y) {
  SignedRank r;
  std::vector<std::pair<double, bool>> d;  // |d_i|, d_i > 0
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    const double di = x[i] - y[i];
    if (std::isnan(di) || di == 0.0) continue;  // a tie within the pair (inf - inf included)
    d.push_back({std::abs(di), di > 0.0});
  }
  std::sort(d.begin(), d.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const std::size_t n = d.size();
  r.n = n;
  if (n == 0) return r;
  // doubled mid-ranks: integers, so that the exact distribution can be counted over them
  std::vector<int> rank2(n);
  double tie_term = 0.0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && d[j].first == d[i].first) ++j;
    const auto twice_mid = static_cast<int>(i + 1 + j);  // 2 x mean of ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k) rank2[k] = twice_mid;
    const auto t = static_cast<double>(j - i);
    tie_term += t * t * t - t;
    i = j;
  }
  int w2 = 0;  // 2 W+
  for (std::size_t k = 0; k < n; ++k)
    if (d[k].second) w2 += rank2[k];
  r.w_plus = 0.5 * w2;
  if (n <= kSignedRankExactMax) {
    // counts[s]: sign assignments whose doubled positive-rank sum is s (at most 2^50: exact in a double)
    const int total = std::accumulate(rank2.begin(), rank2.end(), 0);
    std::vector<double> counts(static_cast<std::size_t>(total) + 1, 0.0);
    counts[0] = 1.0;
    int reach = 0;
    for (const int rk : rank2) {
      for (int s = reach; s >= 0; --s)
        if (counts[static_cast<std::size_t>(s)] != 0.0)
          counts[static_cast<std::size_t>(s + rk)] += counts[static_cast<std::size_t>(s)];
      reach += rk;
    }
    const double all = std::ldexp(1.0, static_cast<int>(n));
    double ge = 0.0, le = 0.0;
    for (int s = 0; s <= total; ++s) {
      if (s >= w2) ge += counts[static_cast<std::size_t>(s)];
      if (s <= w2) le += counts[static_cast<std::size_t>(s)];
    }
    r.p_greater = ge / all;
    r.p_less = le / all;
    r.exact = true;
  } else {
    const double dn = static_cast<double>(n);
    const double mu = dn * (dn + 1.0) / 4.0;
    const double sd = std::sqrt(dn * (dn + 1.0) * (2.0 * dn + 1.0) / 24.0 - tie_term / 48.0);
    if (sd > 0.0) {
      r.p_greater = 1.0 - normal_cdf((r.w_plus - mu - 0.5) / sd);
      r.p_less = normal_cdf((r.w_plus - mu + 0.5) / sd);
    }
  }
  r.p_two_sided = std::min(1.0, 2.0 * std::min(r.p_greater, r.p_less));
  return r;
}

Interval bootstrap_paired_mean_difference_ci(std::span<const double> x, std::span<const double> y, double level,
                                             int resamples, std::uint64_t seed) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n == 0 || resamples < 1) return {};
  std::vector<double> diff(n);
  for (std::size_t i = 0; i < n; ++i) diff[i] = x[i] - y[i];
  Rng rng(seed);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (auto& m : means) m = resampled_mean(diff, rng);
  return percentile_interval(std::move(means), level);
}

std::vector<double> holm_adjust(std::span<const double> p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&p](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adj(m, 1.0);
  double running = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    const double v = std::min(1.0, static_cast<double>(m - k) * p[order[k]]);
    running = std::max(running, v);
    adj[order[k]] = running;
  }
  return adj;
}

}  // namespace pgbench
