#pragma once
// Runs a batch of episodes of the linear policy on a plant, in lockstep, with the reward and
// termination logic of Section III-A. Each episode has its own gains, exploration sigma, start
// state and two random streams (exploration, plant noise), so a batch's result depends only on
// its specs, never on the order or thread it runs on.
#include <cstdint>
#include <span>
#include <vector>

#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

struct EpisodeSpec {
  Vec4 gains = Vec4::Zero();
  double sigma = 0.0;             // N; 0: deterministic policy
  State start{};                  // x_0
  std::uint64_t policy_seed = 0;  // exploration stream
  std::uint64_t plant_seed = 0;   // plant-noise stream
};

struct Trajectory {
  int length = 0;  // steps taken: N, or t + 1 when the state after step t failed
  bool failed = false;
  double ret = 0.0;  // sum of rewards (the paper's cumulated cost, <= 0)
  // recorded only when requested:
  std::vector<State> states;    // length + 1 states; states[0] is the start
  std::vector<double> actions;  // sampled, unclipped u_t
  std::vector<double> forces;   // applied (clipped) force of step t
  std::vector<double> rewards;  // r_t, judged on states[t + 1]
};

// Runs every spec for up to `steps` steps. `out` is resized to specs.size(). With record=false
// only length, failed and ret are filled (the fast path for evaluations).
void rollout(const Plant& plant, std::span<const EpisodeSpec> specs, int steps, bool record,
             std::vector<Trajectory>& out);

// Episode-steps taken by every rollout of this process so far, on all threads (one atomic add
// per rollout): the unit of the figures in docs/performance.md. Never reset.
std::uint64_t plant_steps_taken();

}  // namespace pgbench
