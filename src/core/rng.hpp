#pragma once
// Random numbers that depend on nothing but their seed: the xoshiro256** engine (Blackman &
// Vigna), seeded through splitmix64, with our own uniform and normal samplers. The standard
// library's distributions differ between implementations, so none is used anywhere.
#include <array>
#include <cstdint>
#include <initializer_list>

namespace pgbench {

// One step of splitmix64: a bijective 64-bit mixer, used for seeding and stream derivation.
std::uint64_t splitmix64(std::uint64_t& state);

// Derives the seed of an independent stream from a root seed and a path of stream ids, e.g.
// derive_seed(root, {repeat, kStreamTrain, update, episode}). Each id is folded in with a
// splitmix64 round, so the result depends on the ids and their order, never on a thread.
std::uint64_t derive_seed(std::uint64_t root, std::initializer_list<std::uint64_t> path);

// Named stream ids (the second element of a derivation path). Changing one changes results.
enum Stream : std::uint64_t {
  kStreamInit = 1,        // initial controller of a repeat
  kStreamTestStarts = 2,  // the fixed test set of start states of a repeat
  kStreamTestNoise = 3,   // plant noise of each test episode (noisy plant only)
  kStreamTrain = 4,       // start states, exploration and plant noise of training episodes
  kStreamEstimator = 5,   // estimator-internal draws (FD perturbations)
  kStreamBootstrap = 6,   // bootstrap resampling in the statistics
};

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);

  std::uint64_t next_u64();
  // Uniform on [0, 1) with 53 random bits.
  double uniform();
  // Uniform on [lo, hi); rounding can return hi itself (with probability about 2^-53).
  double uniform(double lo, double hi);
  // Standard normal by Marsaglia's polar method; the second variate of each pair is cached.
  double normal();
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  // Uniform integer in [0, n), unbiased (Lemire's multiply-and-reject).
  std::uint64_t below(std::uint64_t n);

 private:
  std::array<std::uint64_t, 4> s_{};
  double cached_normal_ = 0.0;
  bool has_cached_ = false;
};

}  // namespace pgbench
