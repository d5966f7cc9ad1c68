#pragma once
// One learning run of the paper's protocol (Section III-B): a pure function of the config and
// the repeat index. Every random draw comes from a stream derived from (root seed, repeat, ...),
// so a run gives the same result on any thread, in any order.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

// The fixed test set of a repeat: start states and, for a noisy plant, plant-noise seeds.
struct TestSet {
  std::vector<State> starts;
  std::vector<std::uint64_t> noise_seeds;
};
TestSet make_test_set(const ProtocolConfig& protocol, std::uint64_t repeat);

// The seed reported for a repeat (the root of its streams).
std::uint64_t repeat_seed(std::uint64_t root, std::uint64_t repeat);

struct RunResult {
  int repeat = 0;
  std::uint64_t seed = 0;
  Vec initial_params;  // gains (and sigma when learned)
  Vec final_params;
  bool diverged = false;  // parameters became non-finite; learning stopped there
  int diverged_at_episode = -1;
  int updates = 0;
  int episodes_used = 0;  // training episodes consumed
  std::vector<int> eval_episodes;
  std::vector<double> eval_costs;  // mean test cost at each evaluation point
  bool stopped = false;            // cut short by the stop flag: an incomplete run, never a result
};

// Runs repeat `repeat`. If `episodes_done` is given it is advanced as training episodes finish
// (for progress displays only; it does not influence the run). If `stop` is given and becomes
// true, the run ends at the next evaluation point with `stopped` set.
RunResult run_learning(const Config& cfg, int repeat, std::atomic<std::int64_t>* episodes_done = nullptr,
                       const std::atomic<bool>* stop = nullptr);

// The evaluation points of the protocol: 0, eval_every, 2 eval_every, ... <= episodes, and
// episodes itself when it is not a multiple of eval_every.
std::vector<int> evaluation_points(const ProtocolConfig& p);

}  // namespace pgbench
