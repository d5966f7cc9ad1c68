#pragma once
// One learning run of the paper's protocol (Section III-B): a pure function of the config and
// the repeat index. Every random draw comes from a stream derived from (root seed, repeat, ...),
// so a run gives the same result on any thread, in any order.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "methods/method.hpp"
#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"
#include "registry/run_config.hpp"

namespace pgbench {

// The fixed test set of a repeat: start states and, for a noisy plant, plant-noise seeds.
struct TestSet {
  std::vector<State> starts;
  std::vector<std::uint64_t> noise_seeds;
};
TestSet make_test_set(const ProtocolConfig& protocol, const Plant& plant, std::uint64_t repeat);

// The seed reported for a repeat (the root of its streams).
std::uint64_t repeat_seed(std::uint64_t root, std::uint64_t repeat);

struct RunResult {
  int repeat = 0;
  std::uint64_t seed = 0;
  Vec initial_params;  // gains (and sigma when learned), as ParamLayout
  Vec final_params;
  Vec final_offset;       // u_0 of a method whose controller is affine (ARS V2); empty: none
  bool diverged = false;  // parameters became non-finite, or a test cost passed the plant's
                          // bound (Plant::return_diverged); learning stopped there
  int diverged_at_episode = -1;
  int updates = 0;
  int episodes_used = 0;  // training episodes consumed
  std::vector<int> eval_episodes;
  std::vector<double> eval_costs;  // mean test cost at each evaluation point
  bool stopped = false;            // cut short by the stop flag: an incomplete run, never a result
  // an external method's fault: the repeat ended there without a result (eval_costs holds the
  // tests before it), status "error" in a result file, never a finished job of a sweep
  MethodFault fault;
  bool failed() const { return static_cast<bool>(fault); }
};

// Where an external method's own log lines go (its program's stderr), with the repeat they
// come from; called from worker threads.
using MethodLog = std::function<void(int repeat, const std::string& line)>;

// Runs repeat `repeat`. If `episodes_done` is given it is advanced as training episodes finish
// (for progress displays only; it does not influence the run). If `stop` is given and becomes
// true, the run ends at the next update or evaluation point with `stopped` set.
RunResult run_learning(const Config& cfg, int repeat, std::atomic<std::int64_t>* episodes_done = nullptr,
                       const std::atomic<bool>* stop = nullptr, const MethodLog* log = nullptr);

// Runs the given repeats of one config together, their episodes in shared rollouts (which keeps
// the plant's vector lanes full); returns one result per repeat, in order, each bit for bit
// the result run_learning gives it alone. `stop` ends every repeat at the next update or
// evaluation point. A repeat whose method fails (an external program's fault) ends there; the
// others go on.
std::vector<RunResult> run_learning_group(const Config& cfg, std::span<const int> repeats,
                                          std::atomic<std::int64_t>* episodes_done = nullptr,
                                          const std::atomic<bool>* stop = nullptr, const MethodLog* log = nullptr);

// How many repeats of one config step together at most: 4 repeats of 10 episodes fill five
// 8-lane AVX-512 vectors in training, and 4 x 50 test episodes fill the kernel's chunks.
inline constexpr std::size_t kRepeatsPerGroup = 4;

// Splits items [0, n) into consecutive groups of at most `max_size`, in as many groups as
// keep `threads` workers evenly busy (a multiple of threads when that costs no extra round),
// sizes differing by at most one. Only the speed depends on it, never a result.
std::vector<std::vector<std::size_t>> make_groups(std::size_t n, int threads, std::size_t max_size = kRepeatsPerGroup);

// The evaluation points of the protocol: 0, eval_every, 2 eval_every, ... <= episodes, and
// episodes itself when it is not a multiple of eval_every.
std::vector<int> evaluation_points(const ProtocolConfig& p);

}  // namespace pgbench
