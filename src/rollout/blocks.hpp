#pragma once
// The rollout's fused path (rollout.cpp uses it when the plant has Plant::step_linear): the
// episodes in cache-sized blocks of lanes, each block run for its whole horizon before the next
// starts, with its state, gains and random engines in structure-of-arrays form.
#include <cstdint>
#include <span>
#include <vector>

#include "rollout/rollout.hpp"

namespace pgbench {

// Lanes per block at most. A block's arrays (about 20 doubles per lane) stay in the L1 and L2
// caches over all its steps. Running episodes are packed only within their block, so smaller
// blocks leave more vectors part-filled once episodes fail: at 64 lanes the 216-job sweep took
// as long as the per-pass path, at 256 lanes 13% less CPU (docs/performance.md).
inline constexpr std::size_t kMaxBlockLanes = 256;

// The trajectories' sizes and start states before a rollout of both paths (recorded arrays
// sized for the whole horizon), and their cut to length after it; returns the steps taken.
void size_trajectories(std::span<const EpisodeSpec> specs, std::size_t dim, std::size_t m, int steps, bool record,
                       std::vector<Trajectory>& out);
std::uint64_t cut_trajectories(bool record, std::vector<Trajectory>& out);

// rollout() on the fused path; returns the episode-steps taken.
std::uint64_t rollout_blocks(const Plant& plant, std::span<const EpisodeSpec> specs, int steps, bool record,
                             std::vector<Trajectory>& out);

}  // namespace pgbench
