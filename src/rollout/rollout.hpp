#pragma once
// The rollout engine, the only caller of a plant's step: runs a batch of episodes of the linear
// policy on a plant, in lockstep; the plant judges each step's reward and end. Each episode has
// its own gains, exploration sigma, start state and two random streams (exploration, plant
// noise), so a batch's result depends only on its specs, never on the order or thread it runs on.
//
// The episodes run in cache-sized blocks of lanes, each block for its whole horizon before the
// next starts, with its states, gains and random engines in structure-of-arrays form. Each
// control interval is one of two paths: the engine applies the policy u = K x (+ u_0) (+ sigma
// eps) and the plant steps given the actions (Plant::step_lanes), or, when the plant offers it
// (Plant::steps_linear), the plant's fused pass does both in one vector loop, bit for bit the
// same (tests/test_rollout.cpp).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

// Lanes per block at most. A block's arrays (about 20 doubles per lane) stay in the L1 and L2
// caches over all its steps. Running episodes are packed only within their block, so smaller
// blocks leave more vectors part-filled once episodes fail: at 64 lanes the 216-job sweep took
// as long as the per-pass path, at 256 lanes 13% less CPU (docs/performance.md).
inline constexpr std::size_t kMaxBlockLanes = 256;

struct EpisodeSpec {
  Vec gains;                      // K, row-major (ParamLayout), action_dim x state_dim entries
  double sigma = 0.0;             // action units; 0: deterministic policy
  Vec offset;                     // u_0 of an affine policy u = K x + u_0 (action_dim entries); empty: none
  State start;                    // x_0, state_dim entries
  std::uint64_t policy_seed = 0;  // exploration stream
  std::uint64_t plant_seed = 0;   // plant-noise stream
};

struct Trajectory {
  int length = 0;  // steps taken: N, or t + 1 when the plant ended the episode at step t
  bool failed = false;
  double ret = 0.0;  // sum of rewards (the paper's cumulated cost, <= 0)
  // recorded only when requested, flat: state t at states[t * state_dim], action t at
  // actions[t * action_dim]
  std::size_t state_dim = 0, action_dim = 0;
  std::vector<double> states;   // length + 1 states; state 0 is the start
  std::vector<double> actions;  // sampled, unapplied u_t
  std::vector<double> forces;   // the applied action of step t (the cart-pole's force)
  std::vector<double> rewards;  // r_t, the plant's reward of step t
  const double* state(std::size_t t) const { return states.data() + t * state_dim; }
  const double* action(std::size_t t) const { return actions.data() + t * action_dim; }
  const double* applied(std::size_t t) const { return forces.data() + t * action_dim; }
};

// Runs every spec for up to `steps` steps. `out` is resized to specs.size(). With record=false
// only length, failed and ret are filled (the fast path for evaluations); an episode of a
// deterministic linear policy on a noise-free plant then stops early, with the same length,
// failed and ret, once its state enters the set Plant::settled_set certifies for its gains.
void rollout(const Plant& plant, std::span<const EpisodeSpec> specs, int steps, bool record,
             std::vector<Trajectory>& out);

// Episode-steps taken by every rollout of this process so far, on all threads (one atomic add
// per rollout): the unit of the figures in docs/performance.md. Never reset.
std::uint64_t plant_steps_taken();
// Of those, the steps the early exit of settled episodes did not simulate (Plant::settled_set):
// every episode whose state entered its controller's certified settled set leaves the batch
// there, its remaining steps earning 0. Never reset.
std::uint64_t plant_steps_skipped();

}  // namespace pgbench
