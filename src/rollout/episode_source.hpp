#pragma once
// Where the training episodes of one update come from: start states (from the plant's start
// distribution) and random streams indexed by the episode's position in the batch, derived from
// (root seed, repeat, update, episode), never from a thread or the schedule.
#include <cstddef>
#include <cstdint>

#include "plant/plant.hpp"

namespace pgbench {

class EpisodeSource {
 public:
  EpisodeSource(const Plant& plant, std::uint64_t root, std::uint64_t repeat, std::uint64_t update)
      : plant_(&plant), root_(root), repeat_(repeat), update_(update) {}
  State start(std::size_t episode) const;
  std::uint64_t policy_seed(std::size_t episode) const;
  std::uint64_t plant_seed(std::size_t episode) const;
  // Seed of a method's own draws (e.g. FD perturbations) for this update.
  std::uint64_t estimator_seed() const;
  const Plant& plant() const { return *plant_; }

 private:
  std::uint64_t seed(std::size_t episode, std::uint64_t what) const;
  const Plant* plant_;
  std::uint64_t root_, repeat_, update_;
};

// `count` start states from the plant's distribution, drawn in order from `rng`.
std::vector<State> draw_starts(const Plant& plant, int count, Rng& rng);

}  // namespace pgbench
