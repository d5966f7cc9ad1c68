#pragma once
// The rollout's fused path (rollout.cpp uses it when the plant has Plant::step_linear): the
// episodes in cache-sized blocks of lanes, each block run for its whole horizon before the next
// starts, with its state, gains and random engines in structure-of-arrays form.
#include <cstdint>
#include <span>
#include <vector>

#include "rollout/rollout.hpp"

namespace pgbench {

// Lanes per block at most: a block's arrays stay in the L1 cache over all its steps.
inline constexpr std::size_t kMaxBlockLanes = 64;

// The trajectories' sizes and start states before a rollout of both paths (recorded arrays
// sized for the whole horizon), and their cut to length after it; returns the steps taken.
void size_trajectories(std::span<const EpisodeSpec> specs, std::size_t dim, std::size_t m, int steps, bool record,
                       std::vector<Trajectory>& out);
std::uint64_t cut_trajectories(bool record, std::vector<Trajectory>& out);

// rollout() on the fused path; returns the episode-steps taken.
std::uint64_t rollout_blocks(const Plant& plant, std::span<const EpisodeSpec> specs, int steps, bool record,
                             std::vector<Trajectory>& out);

}  // namespace pgbench
