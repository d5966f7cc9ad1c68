#pragma once
// Random numbers that depend on nothing but their seed: the xoshiro256** engine (Blackman &
// Vigna), seeded through splitmix64, with our own uniform and normal samplers. The standard
// library's distributions differ between implementations, so none is used anywhere.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

#include "core/ziggurat_table.hpp"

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
  kStreamMethod = 7,      // a method's own draws over a whole repeat (Method::reset)
};

namespace detail {
// bits 12-63 of b as a double in [0, 1), exactly (b >> 12) 2^-52, computed without an
// integer-to-double conversion so that it vectorises on every instruction set
inline double unit52(std::uint64_t b) { return std::bit_cast<double>((b >> 12) | 0x3FF0000000000000ULL) - 1.0; }
}  // namespace detail

class RngLanes;

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);

  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform on [0, 1) with 53 random bits.
  double uniform();
  // Uniform on [lo, hi); rounding can return hi itself (with probability about 2^-53).
  double uniform(double lo, double hi);
  // Standard normal by the 256-layer ziggurat (Marsaglia & Tsang 2000): one 64-bit draw gives
  // the layer (bits 0-7), the sign (bit 8) and the abscissa (bits 12-63), disjoint bits as
  // Doornik (2005) advises; about 98.8% of draws end in the fast path below, with no libm call.
  // The rest go to the wedge and tail tests of normal_slow (std::exp, std::log).
  double normal() {
    const std::uint64_t b = next_u64();
    const std::size_t i = b & 0xFF;
    const double z = detail::unit52(b) * detail::kZigguratX[i];
    if (z < detail::kZigguratX[i + 1]) return (b & 0x100) != 0 ? -z : z;
    return normal_slow(i, z, (b & 0x100) != 0);
  }
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  // Uniform integer in [0, n), unbiased (Lemire's multiply-and-reject).
  std::uint64_t below(std::uint64_t n);

 private:
  friend class RngLanes;
  friend void normal_lanes(RngLanes& rngs, std::size_t n, double* out);
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  // the draws of normal() that missed the fast path: layer i, abscissa z, the sign
  double normal_slow(std::size_t i, double z, bool negative);

  std::array<std::uint64_t, 4> s_{};
};

// The states of many engines in structure-of-arrays form: word w of engine i at w * capacity + i.
// What a batch of episodes keeps for its streams, so that normal_lanes steps them in place,
// with no gather or scatter of engine states per draw.
class RngLanes {
 public:
  RngLanes() = default;
  explicit RngLanes(std::size_t capacity) : cap_(capacity), s_(4 * capacity, 0) {}
  std::size_t capacity() const { return cap_; }
  void set(std::size_t i, const Rng& r) {
    for (std::size_t w = 0; w < 4; ++w) s_[w * cap_ + i] = r.s_[w];
  }
  Rng get(std::size_t i) const {
    Rng r;
    for (std::size_t w = 0; w < 4; ++w) r.s_[w] = s_[w * cap_ + i];
    return r;
  }
  // engine `to` takes engine `from`'s state
  void move(std::size_t from, std::size_t to) {
    for (std::size_t w = 0; w < 4; ++w) s_[w * cap_ + to] = s_[w * cap_ + from];
  }

 private:
  friend void normal_lanes(RngLanes& rngs, std::size_t n, double* out);
  std::size_t cap_ = 0;
  std::vector<std::uint64_t> s_;
};

// out[i] = the next normal of engine i of `rngs`, i < n: the same draws and engine states as
// Rng::normal, stepped in place.
void normal_lanes(RngLanes& rngs, std::size_t n, double* out);
// `rows` normals per lane, row by row: out[r * stride + i] is the r-th normal that engine i draws
// (i < n), as `rows` calls of the above (a plant's noise component by component, an action's
// exploration action by action).
void normal_lanes(RngLanes& rngs, std::size_t n, std::size_t rows, std::size_t stride, double* out);

}  // namespace pgbench
