#include "core/rng.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "core/simd.hpp"

namespace pgbench {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t derive_seed(std::uint64_t root, std::initializer_list<std::uint64_t> path) {
  std::uint64_t state = root;
  std::uint64_t h = splitmix64(state);
  for (std::uint64_t id : path) {
    // fold the id into the running hash, then mix
    state = h ^ (id * 0xd1b54a32d192ed03ULL + 0x8bb84b93962eacc9ULL);
    h = splitmix64(state);
  }
  return h;
}

Rng::Rng(std::uint64_t seed) {
  std::uint64_t sm = seed;
  for (auto& w : s_) w = splitmix64(sm);
}

double Rng::uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

double Rng::normal_slow(std::size_t i, double z, bool negative) {
  const auto& x = detail::kZigguratX;
  const auto density = [](double v) { return std::exp(-0.5 * v * v); };
  const auto open_uniform = [this] { return (static_cast<double>(next_u64() >> 11) + 1.0) * 0x1.0p-53; };  // (0, 1]
  for (;;) {
    if (i == 0) {
      // the base layer past R: Marsaglia's exact sampler of the tail z > R
      const double r = detail::kZigguratR;
      double a = 0.0, e = 0.0;
      do {
        a = -std::log(open_uniform()) / r;
        e = -std::log(open_uniform());
      } while (e + e < a * a);
      return negative ? -(r + a) : r + a;
    }
    // the wedge of layer i: a point uniform in heights [f(x_i), f(x_i+1)] under the density?
    const double lo = detail::kZigguratF[i], hi = detail::kZigguratF[i + 1];
    if (lo + uniform() * (hi - lo) < density(z)) return negative ? -z : z;
    // rejected: a fresh draw, the fast path first
    const std::uint64_t b = next_u64();
    i = b & 0xFF;
    negative = (b & 0x100) != 0;
    z = detail::unit52(b) * x[i];
    if (z < x[i + 1]) return negative ? -z : z;
  }
}

namespace {
constexpr std::size_t kLaneChunk = 64;

// the engine step and the ziggurat's fast path of Rng::normal, for lanes [0, n) of a chunk in
// structure-of-arrays form (n <= 64); miss[i] = 1 where the fast path did not accept; returns
// those lanes as a bit mask
PGBENCH_SIMD_CLONES std::uint64_t normal_chunk(std::size_t n, std::uint64_t* __restrict s0,
                                               std::uint64_t* __restrict s1, std::uint64_t* __restrict s2,
                                               std::uint64_t* __restrict s3, std::uint64_t* __restrict bits,
                                               double* __restrict z, std::uint64_t* __restrict miss,
                                               double* __restrict out) {
  const auto& x = detail::kZigguratX;
  std::uint64_t misses = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // xoshiro256**, as Rng::next_u64
    const std::uint64_t m = s1[i] * 5;
    const std::uint64_t b = ((m << 7) | (m >> 57)) * 9;
    const std::uint64_t t = s1[i] << 17;
    const std::uint64_t a2 = s2[i] ^ s0[i], a3 = s3[i] ^ s1[i];
    const std::uint64_t a1 = s1[i] ^ a2, a0 = s0[i] ^ a3;
    s0[i] = a0;
    s1[i] = a1;
    s2[i] = a2 ^ t;
    s3[i] = (a3 << 45) | (a3 >> 19);
    // as Rng::normal
    const std::size_t layer = b & 0xFF;
    const double v = detail::unit52(b) * x[layer];
    bits[i] = b;
    z[i] = v;
    miss[i] = v < x[layer + 1] ? 0 : 1;
    misses |= miss[i] << i;
    out[i] = (b & 0x100) != 0 ? -v : v;
  }
  return misses;
}
}  // namespace

void normal_lanes(RngLanes& rngs, std::size_t n, double* out) {
  alignas(64) std::uint64_t bits[kLaneChunk], miss[kLaneChunk];
  alignas(64) double z[kLaneChunk];
  const std::size_t cap = rngs.cap_;
  std::uint64_t* const s = rngs.s_.data();
  for (std::size_t j = 0; j < n; j += kLaneChunk) {
    const std::size_t m = std::min(kLaneChunk, n - j);
    for (std::uint64_t left =
             normal_chunk(m, s + j, s + cap + j, s + 2 * cap + j, s + 3 * cap + j, bits, z, miss, out + j);
         left != 0; left &= left - 1) {
      const auto i = static_cast<std::size_t>(std::countr_zero(left));
      Rng r = rngs.get(j + i);
      out[j + i] = r.normal_slow(bits[i] & 0xFF, z[i], (bits[i] & 0x100) != 0);
      rngs.set(j + i, r);
    }
  }
}

void normal_lanes(RngLanes& rngs, std::size_t n, std::size_t rows, std::size_t stride, double* out) {
  for (std::size_t r = 0; r < rows; ++r) normal_lanes(rngs, n, out + r * stride);
}

std::uint64_t Rng::below(std::uint64_t n) {
  if (n == 0) return 0;
  __extension__ typedef unsigned __int128 u128;
  u128 m = static_cast<u128>(next_u64()) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = static_cast<u128>(next_u64()) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

}  // namespace pgbench
