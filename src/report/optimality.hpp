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

// "0.053" style text for a gap, or "-" for none.
std::string gap_text(double gap);

}  // namespace pgbench::report
