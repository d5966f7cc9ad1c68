#pragma once
// Aggregate statistics over several tasks with several runs each, after rliable (Agarwal et al.,
// "Deep reinforcement learning at the edge of the statistical precipice", NeurIPS 2021): the
// interquartile mean, the probability of improvement, performance profiles, and stratified
// bootstrap confidence intervals of the first two. Higher scores are better everywhere.
//
// Scores come as TaskScores, scores[task][run]; tasks may have different numbers of runs.
// Preconditions (std::invalid_argument otherwise): at least one task, at least one run in every
// task, finite scores (+-inf rank as extremes but make a mean meaningless), and for the
// intervals 0 < level < 1 and resamples >= 1.
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "stats/stats.hpp"

namespace pgbench {

using TaskScores = std::vector<std::vector<double>>;  // scores[task][run]

// Interquartile mean (IQM): the mean of the middle 50% of the sorted sample. rliable computes it
// as scipy.stats.trim_mean(x, proportiontocut=0.25), and so does this: with n = x.size(), it
// cuts k = floor(n / 4) values from each end and averages sorted[k .. n - k) (so for n < 4
// nothing is cut and it is the mean). x must be non-empty.
double interquartile_mean(std::span<const double> x);
// The IQM of all runs of all tasks pooled into one sample, as rliable aggregates.
double interquartile_mean(const TaskScores& tasks);

// One stratified bootstrap resample of `tasks` into `out`: each task's runs drawn with
// replacement, as many as it has, task by task and run by run from `rng`.
void stratified_resample(const TaskScores& tasks, Rng& rng, TaskScores& out);

// Percentile interval at `level` of the pooled IQM over `resamples` stratified resamples, drawn
// in order from one stream seeded by `seed` (deterministic).
Interval iqm_stratified_bootstrap_ci(const TaskScores& tasks, double level, int resamples, std::uint64_t seed);

// rliable's probability of improvement P(X > Y): for each task the normalised Mann-Whitney
// statistic (1 / (n m)) sum_i sum_j S(x_i, y_j), S = 1 if x_i > y_j, 1/2 if equal, 0 otherwise,
// then the mean over tasks. x and y must have the same number of tasks. P(X > Y) + P(Y > X) = 1.
double probability_of_improvement(const TaskScores& x, const TaskScores& y);
// Percentile interval of P(X > Y) over `resamples` stratified resamples of x and of y, each on its
// own (rliable's independent stratified bootstrap); each resample draws x's runs, then y's.
Interval probability_of_improvement_ci(const TaskScores& x, const TaskScores& y, double level, int resamples,
                                       std::uint64_t seed);

// Performance profile (rliable's run-score distribution): for each tau, the mean over tasks of
// the fraction of that task's runs scoring strictly above tau. Non-increasing in tau.
std::vector<double> performance_profile(const TaskScores& tasks, std::span<const double> taus);
// n evenly spaced thresholds from lo to hi, both included (numpy.linspace: n = 1 gives {lo}).
std::vector<double> profile_thresholds(double lo, double hi, int n);

// Expected validation performance (Dodge, Gururangan, Card, Schwartz & Smith, "Show Your Work:
// Improved Reporting of Experimental Results", EMNLP 2019, eq. 1): the expected best of n
// configurations drawn at random, with replacement, from the N that were tried, whose
// validation scores are `scores` (higher is better): with v_(1) <= ... <= v_(N) sorted,
// E[max of n] = sum_i v_(i) ((i/N)^n - ((i-1)/N)^n). Entry n-1 of the result is n's, for
// n = 1 .. max_n: the mean of the scores at n = 1, rising to the best as n grows. scores must be
// non-empty.
std::vector<double> expected_best_of(std::span<const double> scores, int max_n);

// The rule that picks a tuning's configuration (`pgbench tune` and the report's tuning section,
// docs/usage.md#tuning): fewer diverged tuning repeats rank first, then the higher interquartile
// mean of the final test costs (higher is better; a non-finite final cost counts as -inf, and so
// does an IQM that is not a number). The IQM alone ignores a quarter of the repeats at each end,
// where a step size that diverges now and then hides; the count of diverged repeats sees them.
struct TuningScore {
  int diverged = 0;              // tuning repeats that diverged
  double iqm_final = -INFINITY;  // the IQM of the final test costs
};
TuningScore tuning_score(std::span<const double> finals, int diverged);
// Whether `a` ranks strictly above `b` (equal scores: neither; the first in grid order wins).
bool ranks_above(const TuningScore& a, const TuningScore& b);

}  // namespace pgbench
