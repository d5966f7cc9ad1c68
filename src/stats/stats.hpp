#pragma once
// Aggregates over repeats, computed in one place from the raw per-repeat values (which the
// result files keep beside them).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "stats/level.hpp"

namespace pgbench {

double mean(std::span<const double> x);
// Sample standard deviation (n - 1 in the denominator); 0 for fewer than two values.
double stddev(std::span<const double> x);

struct Interval {
  double lo = 0.0, hi = 0.0;
};
class Rng;
// The mean of one bootstrap resample of x (x.size() draws with replacement).
double resampled_mean(std::span<const double> x, Rng& rng);
// The central `level` interval of `values` (percentiles, linear interpolation).
Interval percentile_interval(std::vector<double> values, double level);
// Percentile bootstrap confidence interval of the mean, `resamples` resamples from a stream
// seeded by `seed` (deterministic).
Interval bootstrap_mean_ci(std::span<const double> x, double level, int resamples, std::uint64_t seed);

struct CurvePoint {
  int episode = 0;
  double mean = 0.0, std = 0.0;
  Interval ci95;
  int n = 0;
};

struct CurveSummary {
  double initial = 0.0;  // mean cost at the first evaluation point
  double best = 0.0;     // best (highest) value of the mean curve
  int best_episode = 0;
  std::vector<LevelReach> reached;  // each level's first evaluation episode with mean >= it, in order
};

// values[k][p]: cost of repeat k at evaluation point p.
std::vector<CurvePoint> curve_statistics(const std::vector<int>& episodes,
                                         const std::vector<std::vector<double>>& values, std::uint64_t seed);
std::optional<int> first_reaching(const std::vector<CurvePoint>& curve, double level);
CurveSummary summarize(const std::vector<CurvePoint>& curve, const std::vector<Level>& levels);

}  // namespace pgbench
