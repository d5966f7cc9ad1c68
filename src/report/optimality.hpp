#pragma once
// Every learner's distance from the best linear controller: the per-repeat optimality gap
// (J_best - J_learned) / |J_best| of an experiment's final controllers (0: optimal, 0.5: half the
// optimum's cost again), paired by repeat. For a plant with a closed form (the LQR) the result
// file carries each run's exact gap; otherwise it comes from `pgbench optimum` files, whose
// per-repeat optimum was found on the same repeat's test set.
#include <optional>
#include <string>
#include <vector>

#include "report/experiments.hpp"

namespace pgbench::report {

// One `pgbench optimum` result: per repeat, the best test cost (a return) found.
struct Optimum {
  std::string file;
  Json config;                // its resolved config: the plant, init and test it was found for
  std::vector<double> costs;  // per repeat
  bool exact = false;         // the LQR's closed form (then one cost for every repeat)
  std::string budget;         // "8 restarts x 20,000 evaluations" or "exact"
};

// Reads `pgbench optimum` result files. Throws InputError / ConfigError.
std::vector<Optimum> load_optima(const std::vector<std::string>& files);

struct Gaps {
  std::vector<double> per_repeat;  // in repeat order
  std::string source;              // "exact J(K)" or the optimum file's name
};

// The experiment's per-repeat gaps: the exact ones of its result file if it has them, otherwise
// those against the first optimum found for the same plant, initial controllers and test
// (protocol.seed, test_episodes, test_steps) with at least as many repeats; nullopt if none.
std::optional<Gaps> repeat_gaps(const Experiment& x, const std::vector<Optimum>& optima);

// Every learner's score normalised by the optimum, per repeat: s = (R - R0)/(R* - R0), with R the
// return (the test's cost) of the final controller, R0 that of the repeat's initial controller
// and R* that of the best linear controller for the same test (1: optimal, 0: no better than the
// initial controller, below 0: worse). All three are exact J(K) where the result file has exact
// gaps (the LQR; R0 is the plant's closed form at the initial gains); the test costs against the
// exact optimum for a controller with no exact J(K) on such a plant (an affine one); else test
// costs against the optimum file's per-repeat best (the same test set). A diverged run (its
// status, or a non-finite value) has no score here: the page gives it its task's worst score.
// Where R0 >= R* on a sampled path (a test estimate of R0 against the optimum), the repeat has
// no scale to be scored on: it is left out and counted in `unscored`. ConfigError when that
// happens on the exact path (then the optimum is no optimum of this task).
struct Scores {
  std::vector<std::optional<double>> per_repeat;  // the scored repeats in repeat order; nullopt: diverged
  int unscored = 0;                               // repeats left out: R0 >= R* on a sampled path
  std::string source;                             // as Gaps::source
};
std::optional<Scores> repeat_scores(const Experiment& x, const std::vector<Optimum>& optima);

// "0.053" style text for a gap, or "-" for none.
std::string gap_text(double gap);

}  // namespace pgbench::report
