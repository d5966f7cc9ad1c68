#pragma once
// Two-sample tests for comparing learning results across repeats: the Mann-Whitney U test
// (exact null distribution without ties, normal approximation with tie and continuity
// correction otherwise), a bootstrap confidence interval of the difference of means, and
// Holm's step-down adjustment for a family of tests.
#include <cstdint>
#include <span>
#include <vector>

#include "stats/stats.hpp"

namespace pgbench {

struct MannWhitney {
  double u = 0.0;          // U of x: pairs (x_i, y_j) with x_i > y_j, ties counted 1/2
  double p_greater = 1.0;  // one-sided: P(U >= u) under H0 (x tends to be larger)
  double p_less = 1.0;     // one-sided: P(U <= u) under H0 (x tends to be smaller)
  double p_two_sided = 1.0;
  bool exact = false;  // exact null distribution (no ties, both samples <= kExactMax)
};
inline constexpr std::size_t kMannWhitneyExactMax = 50;

// Both samples non-empty; values may be +-inf (they rank as extremes), not NaN.
MannWhitney mann_whitney(std::span<const double> x, std::span<const double> y);

// Percentile bootstrap interval of mean(x) - mean(y): each sample resampled on its own,
// `resamples` times, from a stream seeded by `seed`. Values must be finite.
Interval bootstrap_mean_difference_ci(std::span<const double> x, std::span<const double> y, double level, int resamples,
                                      std::uint64_t seed);

// The Wilcoxon signed-rank test of paired differences d_i = x_i - y_i (Wilcoxon 1945): zero
// differences are dropped (scipy's zero_method "wilcox"), the others ranked by |d| with
// mid-ranks for ties. The null distribution is exact for up to kSignedRankExactMax non-zero
// differences: every one of the 2^n sign assignments of the observed ranks, counted over doubled
// ranks (integers also with mid-ranks), so the test is the exact conditional one with ties too;
// above, the normal approximation with tie and continuity correction. Values may be +-inf (they
// rank as extremes); a difference inf - inf counts as zero.
struct SignedRank {
  double w_plus = 0.0;     // sum of the ranks of the positive differences
  std::size_t n = 0;       // non-zero differences
  double p_greater = 1.0;  // one-sided: P(W+ >= w_plus) under H0 (x tends to be larger)
  double p_less = 1.0;     // one-sided: P(W+ <= w_plus) under H0 (x tends to be smaller)
  double p_two_sided = 1.0;
  bool exact = false;
};
inline constexpr std::size_t kSignedRankExactMax = 50;
SignedRank wilcoxon_signed_rank(std::span<const double> x, std::span<const double> y);

// Percentile bootstrap interval of the mean of the paired differences x_i - y_i: the pairs
// resampled together, `resamples` times, from a stream seeded by `seed`. Values must be finite.
Interval bootstrap_paired_mean_difference_ci(std::span<const double> x, std::span<const double> y, double level,
                                             int resamples, std::uint64_t seed);

// Holm-Bonferroni adjusted p-values (monotone, capped at 1), in the input order.
std::vector<double> holm_adjust(std::span<const double> p);

// Standard normal cumulative distribution function.
double normal_cdf(double z);

}  // namespace pgbench
