#pragma once
// The best linear controller of a plant for the protocol's test, the limit of every learner:
// for a plant with a closed form (the LQR) the exact optimum of J(K), otherwise a heavy offline
// search of the deterministic test cost on one repeat's test set.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"
#include "registry/run_config.hpp"

namespace pgbench {

struct SearchBudget {
  int restarts = 8;         // CMA-ES runs, each from a repeat's initial controller
  int evaluations = 20000;  // test-set evaluations per run
  double sigma0 = 2.0;      // gain units, each run's initial step size
  // run 0 starts from the LQR gain (Q = I, R = I) of the plant's linearisation when that gain
  // exists and stabilises the linearised loop; the other runs from the initial controllers
  bool lqr_start = true;
};

struct SearchRun {
  Vec start, gains;   // where the run started and the best gains it evaluated
  std::string from;   // "lqr" (the linearisation's LQR gain) or "init k" (repeat k's initial controller)
  double cost = 0.0;  // their mean test cost (a return: higher is better)
  int evaluations = 0;
};

struct SearchResult {
  Vec gains;  // the best of every run
  double cost = 0.0;
  std::vector<SearchRun> runs;  // in restart order
};

// CMA-ES (methods/cma_es.hpp, lambda = 4 + floor(3 ln n) per generation; a run whose
// covariance degenerates restarts at its best gains) on the mean test cost of the noise-free
// policy over repeat `repeat`'s test set (its starts and, for a noisy plant, its fixed noise
// streams, so the objective is deterministic). With lqr_start, run 0 starts from the LQR gain
// of the linearisation (if it exists and stabilises it) and run r >= 1 from the initial
// controller of repeat r - 1; without, run r from that of repeat r (init.kind). Run r draws
// from derive_seed(protocol.seed, {repeat, r}). Each generation's candidates run in one rollout.
SearchResult search_optimum(const Config& cfg, int repeat, const SearchBudget& budget);

// The exact optimum of a plant that knows its cost in closed form (the LQR): the DARE gain with
// its finite-horizon cost, and the best static gain for the horizon protocol.test_steps.
struct ExactOptimum {
  Vec dare_gains;
  double dare_cost = 0.0;  // -J(K_dare) over the horizon
  double dare_residual = 0.0;
  int dare_iterations = 0;
  double dare_trace_p = 0.0;  // tr P: with W = I, the infinite-horizon average cost of K_dare
  Vec gains;                  // the finite-horizon optimum
  double cost = 0.0;          // -J*
  double gradient_norm = 0.0;
  int iterations = 0;
  bool converged = false;
};
std::optional<ExactOptimum> exact_optimum(const Plant& plant, int steps);

}  // namespace pgbench
