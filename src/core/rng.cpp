#include "core/rng.hpp"

#include <cmath>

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
    const double lo = density(x[i]), hi = density(x[i + 1]);
    if (lo + uniform() * (hi - lo) < density(z)) return negative ? -z : z;
    // rejected: a fresh draw, the fast path first
    const std::uint64_t b = next_u64();
    i = b & 0xFF;
    negative = (b & 0x100) != 0;
    z = static_cast<double>(b >> 11) * 0x1.0p-53 * x[i];
    if (z < x[i + 1]) return negative ? -z : z;
  }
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
