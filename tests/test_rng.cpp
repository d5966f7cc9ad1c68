// Tests of core/rng: the xoshiro256** engine, its seeding, stream derivation and samplers.
#include <algorithm>
#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <vector>

#include "core/rng.hpp"

using pgbench::derive_seed;
using pgbench::Rng;

namespace {

// Sample mean, variance, skewness and kurtosis (central moments, two passes).
struct Moments {
  double mean = 0.0, var = 0.0, skew = 0.0, kurt = 0.0;
};

Moments moments(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  double m = 0.0;
  for (double v : x) m += v;
  m /= n;
  double m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (double v : x) {
    const double d = v - m;
    m2 += d * d;
    m3 += d * d * d;
    m4 += d * d * d * d;
  }
  m2 /= n;
  m3 /= n;
  m4 /= n;
  return {m, m2, m3 / std::pow(m2, 1.5), m4 / (m2 * m2)};
}

// The reference xoshiro256** of Blackman & Vigna (prng.di.unimi.it/xoshiro256starstar.c),
// written out independently of src/, seeded by splitmix64 as rng.hpp documents.
struct ReferenceXoshiro {
  std::array<std::uint64_t, 4> s{};
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  explicit ReferenceXoshiro(std::uint64_t seed) {
    std::uint64_t z = seed;
    for (auto& w : s) {
      std::uint64_t r = (z += 0x9e3779b97f4a7c15ULL);
      r = (r ^ (r >> 30)) * 0xbf58476d1ce4e5b9ULL;
      r = (r ^ (r >> 27)) * 0x94d049bb133111ebULL;
      w = r ^ (r >> 31);
    }
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
    const std::uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }
};

constexpr std::size_t kSamples = 200000;

}  // namespace

TEST_CASE("rng: golden values of the stream for seed 42", "[rng]") {
  // These constants pin the random stream: every result of pgbench (start states, exploration,
  // noise) derives from it, so a change here means all published results silently change.
  // Update them only deliberately, together with a note in the changelog.
  Rng r(42);
  CHECK(r.next_u64() == 0x15780b2e0c2ec716ULL);
  CHECK(r.next_u64() == 0x6104d9866d113a7eULL);
  CHECK(r.next_u64() == 0xae17533239e499a1ULL);

  // the stream derivation is pinned the same way: it decides which stream each repeat,
  // purpose, update and episode gets
  CHECK(derive_seed(42, {}) == 0xbdd732262feb6e95ULL);
  CHECK(derive_seed(42, {0, pgbench::kStreamTrain, 3, 7}) == 0xdd510e8660b46f67ULL);

  // and the samplers on top of it (these normals come from the ziggurat's fast path, which
  // needs no libm, hence exact)
  Rng s(42);
  CHECK(s.uniform() == 0.083862971059882163);
  CHECK(s.normal() == 0x1.2c8cd6d008acbp-1);
  CHECK(s.normal() == -0x1.c978a68362543p-1);
  CHECK(s.normal() == 0x1.37064cee8dd3bp+0);
}

TEST_CASE("rng: splitmix64 matches its reference output", "[rng]") {
  // Published first output of splitmix64 from state 0 (Vigna's splitmix64.c).
  std::uint64_t state = 0;
  CHECK(pgbench::splitmix64(state) == 0xe220a8397b1dcdafULL);
  CHECK(state == 0x9e3779b97f4a7c15ULL);
}

TEST_CASE("rng: engine equals the reference xoshiro256**", "[rng]") {
  for (std::uint64_t seed : {0ULL, 1ULL, 42ULL, 0xdeadbeefcafef00dULL}) {
    Rng r(seed);
    ReferenceXoshiro ref(seed);
    for (int i = 0; i < 1000; ++i) REQUIRE(r.next_u64() == ref.next());
  }
}

TEST_CASE("rng: same seed gives the same stream, different seeds differ", "[rng]") {
  Rng a(123), b(123), c(124);
  int equal_ac = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t xa = a.next_u64();
    REQUIRE(xa == b.next_u64());
    if (xa == c.next_u64()) ++equal_ac;
  }
  CHECK(equal_ac == 0);

  // the samplers are reproducible too
  Rng n1(7), n2(7);
  for (int i = 0; i < 1001; ++i) {
    REQUIRE(n1.normal() == n2.normal());
    REQUIRE(n1.uniform() == n2.uniform());
    REQUIRE(n1.below(17) == n2.below(17));
  }
  // default-constructed engines agree with seed 0
  Rng d0, z0(0);
  CHECK(d0.next_u64() == z0.next_u64());
}

TEST_CASE("rng: derive_seed depends on root, ids and their order", "[rng]") {
  const std::uint64_t root = 20070101;
  // deterministic
  CHECK(derive_seed(root, {1, 4, 7, 9}) == derive_seed(root, {1, 4, 7, 9}));
  // order of the path matters
  CHECK(derive_seed(root, {1, 2}) != derive_seed(root, {2, 1}));
  CHECK(derive_seed(root, {0, pgbench::kStreamTrain, 3, 5}) != derive_seed(root, {0, pgbench::kStreamTrain, 5, 3}));
  // the root matters
  CHECK(derive_seed(root, {1, 2}) != derive_seed(root + 1, {1, 2}));
  // the path length matters (a trailing 0 is not a no-op)
  CHECK(derive_seed(root, {1}) != derive_seed(root, {1, 0}));
  CHECK(derive_seed(root, {}) != derive_seed(root, {0}));
  // every id matters
  CHECK(derive_seed(root, {0, 1, 2}) != derive_seed(root, {0, 1, 3}));
  CHECK(derive_seed(root, {0, 1, 2}) != derive_seed(root, {1, 1, 2}));

  // a grid of nearby paths gives distinct seeds (no structure-induced collisions)
  std::set<std::uint64_t> seen;
  int count = 0;
  for (std::uint64_t rep = 0; rep < 8; ++rep)
    for (std::uint64_t stream = 1; stream <= 6; ++stream)
      for (std::uint64_t e = 0; e < 40; ++e) {
        seen.insert(derive_seed(root, {rep, stream, e}));
        ++count;
      }
  CHECK(seen.size() == static_cast<std::size_t>(count));
}

TEST_CASE("rng: uniform() lies in the unit interval with mean 1/2 and variance 1/12", "[rng]") {
  Rng r(2024);
  std::vector<double> x(kSamples);
  double lo = 1.0, hi = 0.0;
  for (auto& v : x) {
    v = r.uniform();
    REQUIRE(v >= 0.0);
    REQUIRE(v < 1.0);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const Moments m = moments(x);
  const double n = static_cast<double>(kSamples);
  // 5 standard errors: se(mean) = sqrt(1/12 / n), se(var) = sqrt((1/80 - 1/144) / n)
  CHECK(std::abs(m.mean - 0.5) < 5.0 * std::sqrt(1.0 / 12.0 / n));
  CHECK(std::abs(m.var - 1.0 / 12.0) < 5.0 * std::sqrt((1.0 / 80.0 - 1.0 / 144.0) / n));
  CHECK(std::abs(m.skew) < 0.02);
  // the sample covers the interval
  CHECK(lo < 1e-4);
  CHECK(hi > 1.0 - 1e-4);

  // ten equal bins: chi-square with 9 degrees of freedom (p = 1e-5 at ~ 37.5)
  std::array<double, 10> bins{};
  for (double v : x) bins[static_cast<std::size_t>(v * 10.0)] += 1.0;
  double chi2 = 0.0;
  for (double b : bins) chi2 += (b - n / 10.0) * (b - n / 10.0) / (n / 10.0);
  CHECK(chi2 < 37.5);
}

TEST_CASE("rng: uniform(lo, hi) lies between lo and hi", "[rng]") {
  Rng r(99);
  double sum = 0.0;
  const int n = 50000;
  double lo_seen = 1e9, hi_seen = -1e9;
  for (int i = 0; i < n; ++i) {
    const double v = r.uniform(-2.5, 4.0);
    REQUIRE(v >= -2.5);
    REQUIRE(v < 4.0);
    lo_seen = std::min(lo_seen, v);
    hi_seen = std::max(hi_seen, v);
    sum += v;
  }
  // mean 0.75, sd of the mean 6.5/sqrt(12 n)
  CHECK(std::abs(sum / n - 0.75) < 5.0 * 6.5 / std::sqrt(12.0 * n));
  CHECK(lo_seen < -2.49);
  CHECK(hi_seen > 3.99);
  // a degenerate interval returns its end
  CHECK(r.uniform(3.0, 3.0) == 3.0);
}

TEST_CASE("rng: normal() has mean 0, variance 1, skewness 0, kurtosis 3", "[rng]") {
  Rng r(31337);
  std::vector<double> x(kSamples);
  for (auto& v : x) {
    v = r.normal();
    REQUIRE(std::isfinite(v));
  }
  const Moments m = moments(x);
  const double n = static_cast<double>(kSamples);
  // 5 standard errors of the normal sample moments
  CHECK(std::abs(m.mean) < 5.0 / std::sqrt(n));
  CHECK(std::abs(m.var - 1.0) < 5.0 * std::sqrt(2.0 / n));
  CHECK(std::abs(m.skew) < 5.0 * std::sqrt(6.0 / n));
  CHECK(std::abs(m.kurt - 3.0) < 5.0 * std::sqrt(24.0 / n));

  // tail mass: P(|z| > 2) = 0.0455, P(|z| > 3) = 0.0027
  double t2 = 0.0, t3 = 0.0;
  for (double v : x) {
    if (std::abs(v) > 2.0) t2 += 1.0;
    if (std::abs(v) > 3.0) t3 += 1.0;
  }
  CHECK(std::abs(t2 / n - 0.0455003) < 5.0 * std::sqrt(0.0455 * 0.9545 / n));
  CHECK(std::abs(t3 / n - 0.0026998) < 5.0 * std::sqrt(0.0027 * 0.9973 / n));

  // consecutive variates are uncorrelated
  double c = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) c += x[i] * x[i + 1];
  CHECK(std::abs(c / (n - 1.0)) < 5.0 / std::sqrt(n));
}

TEST_CASE("rng: normal() follows the normal CDF everywhere, tail and wedges included", "[rng]") {
  // 2e6 draws: the Kolmogorov-Smirnov distance against Phi, and the mass in bands that only the
  // ziggurat's slow paths produce (the tail past R, the wedge of the top layer near 0)
  Rng r(2718);
  const std::size_t n = 2000000;
  std::vector<double> x(n);
  for (auto& v : x) v = r.normal();
  std::sort(x.begin(), x.end());
  const auto phi = [](double v) { return 0.5 * std::erfc(-v / std::sqrt(2.0)); };
  double d = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = phi(x[i]);
    d = std::max({d, f - static_cast<double>(i) / static_cast<double>(n),
                  static_cast<double>(i + 1) / static_cast<double>(n) - f});
  }
  // P(sqrt(n) D > 1.95) = 0.001 (Kolmogorov distribution)
  CHECK(std::sqrt(static_cast<double>(n)) * d < 1.95);
  const auto band = [&](double lo, double hi) {
    const auto a = std::lower_bound(x.begin(), x.end(), lo), b = std::lower_bound(x.begin(), x.end(), hi);
    const double observed = static_cast<double>(b - a), expected = static_cast<double>(n) * (phi(hi) - phi(lo));
    return std::abs(observed - expected) / std::sqrt(expected);  // in standard errors
  };
  const double big = std::numeric_limits<double>::infinity();
  CHECK(band(pgbench::detail::kZigguratR, big) < 5.0);  // the tail sampler: about 258 draws
  CHECK(band(-big, -pgbench::detail::kZigguratR) < 5.0);
  CHECK(band(4.5, big) + band(-big, -4.5) < 8.0);  // deep tail: about 7 draws each
  CHECK(band(0.0, 0.1) < 5.0);                     // the top layer's wedge
  CHECK(band(-0.1, 0.0) < 5.0);
  for (int k = -12; k < 12; ++k) CHECK(band(0.25 * k, 0.25 * (k + 1)) < 5.0);
  CHECK(x.front() < -4.5);
  CHECK(x.back() > 4.5);
}

TEST_CASE("rng: normal() passes a fine chi-square test (the ziggurat's wedges)", "[rng]") {
  // 10^7 draws in 160 bins of width 0.05 on [-4, 4] plus the two tails: sensitive to the
  // wedge test, which about 1.2% of the draws go through (accepting every wedge point, a bug
  // that the moments and the KS distance at 2e6 draws miss, gives a chi-square in the thousands)
  Rng r(161803);
  constexpr int kBins = 160;
  constexpr double kWidth = 0.05, kLo = -4.0;
  std::array<double, kBins + 2> counts{};
  const long draws = 10000000;
  for (long k = 0; k < draws; ++k) {
    const double v = r.normal();
    const double pos = std::floor((v - kLo) / kWidth);
    const int bin = pos < 0.0 ? 0 : (pos >= kBins ? kBins + 1 : static_cast<int>(pos) + 1);
    counts[static_cast<std::size_t>(bin)] += 1.0;
  }
  const auto phi = [](double v) { return 0.5 * std::erfc(-v / std::sqrt(2.0)); };
  double chi2 = 0.0;
  for (int b = 0; b < kBins + 2; ++b) {
    const double lo = b == 0 ? -std::numeric_limits<double>::infinity() : kLo + kWidth * (b - 1);
    const double hi = b == kBins + 1 ? std::numeric_limits<double>::infinity() : kLo + kWidth * b;
    const double e = static_cast<double>(draws) * (phi(hi) - phi(lo));
    const double o = counts[static_cast<std::size_t>(b)];
    chi2 += (o - e) * (o - e) / e;
  }
  // 161 degrees of freedom: mean 161, standard deviation 17.9; 4.5 of them above the mean
  CHECK(chi2 < 161.0 + 4.5 * std::sqrt(2.0 * 161.0));
}

TEST_CASE("rng: normal(mean, stddev) scales and shifts", "[rng]") {
  Rng a(5), b(5);
  for (int i = 0; i < 100; ++i) {
    const double z = a.normal();
    CHECK(b.normal(3.0, 0.5) == Approx(3.0 + 0.5 * z).epsilon(1e-15));
  }
}

TEST_CASE("rng: below(n) is in range and unbiased", "[rng]") {
  Rng r(77);
  CHECK(r.below(0) == 0);
  for (int i = 0; i < 100; ++i) REQUIRE(r.below(1) == 0);

  // small n: chi-square over 7 buckets, 6 degrees of freedom (p = 1e-5 at ~ 33.1)
  {
    const std::uint64_t n = 7;
    const int draws = 140000;
    std::array<double, 7> counts{};
    for (int i = 0; i < draws; ++i) {
      const std::uint64_t v = r.below(n);
      REQUIRE(v < n);
      counts[v] += 1.0;
    }
    const double e = draws / 7.0;
    double chi2 = 0.0;
    for (double c : counts) chi2 += (c - e) * (c - e) / e;
    CHECK(chi2 < 33.1);
  }

  // large n = 3 * 2^62: a modulo reduction would put half of the mass in the lowest third;
  // unbiased sampling gives each third 1/3
  {
    const std::uint64_t n = 3ULL << 62;
    const std::uint64_t third = 1ULL << 62;
    const int draws = 60000;
    std::array<double, 3> counts{};
    for (int i = 0; i < draws; ++i) {
      const std::uint64_t v = r.below(n);
      REQUIRE(v < n);
      counts[v / third] += 1.0;
    }
    const double e = draws / 3.0;
    for (double c : counts) CHECK(std::abs(c - e) < 5.0 * std::sqrt(e * 2.0 / 3.0));
  }

  // the largest n: every value but ~0 is allowed, values stay below n
  {
    const std::uint64_t n = ~0ULL;
    for (int i = 0; i < 1000; ++i) REQUIRE(r.below(n) < n);
  }
  // n = 2^63 + 1, just above a power of two: the rejection loop is hit about half the time
  {
    const std::uint64_t n = (1ULL << 63) + 1;
    int upper = 0;
    for (int i = 0; i < 20000; ++i) {
      const std::uint64_t v = r.below(n);
      REQUIRE(v < n);
      if (v >= (1ULL << 62)) ++upper;
    }
    // P(v >= 2^62) is ~ 1/2
    CHECK(std::abs(upper / 20000.0 - 0.5) < 5.0 * std::sqrt(0.25 / 20000.0));
  }
}

TEST_CASE("rng: normal_lanes draws bit for bit what normal() draws lane by lane", "[rng]") {
  // ragged lane counts across the 64-lane chunks; about 1.2% of the draws take the slow path
  for (std::size_t n : {std::size_t{1}, std::size_t{7}, std::size_t{64}, std::size_t{65}, std::size_t{130}}) {
    CAPTURE(n);
    pgbench::RngLanes lanes(n);
    std::vector<Rng> alone;
    for (std::size_t i = 0; i < n; ++i) {
      lanes.set(i, Rng(1000 + i));
      alone.emplace_back(1000 + i);
    }
    std::vector<double> out(n);
    int differ = 0, slow = 0;
    for (int round = 0; round < 400; ++round) {
      pgbench::normal_lanes(lanes, n, out.data());
      for (std::size_t i = 0; i < n; ++i) {
        const double v = alone[i].normal();
        differ += std::bit_cast<std::uint64_t>(v) == std::bit_cast<std::uint64_t>(out[i]) ? 0 : 1;
      }
    }
    // the engines end in the same states
    for (std::size_t i = 0; i < n; ++i) differ += lanes.get(i).next_u64() == alone[i].next_u64() ? 0 : 1;
    for (std::size_t i = 0; i < n; ++i) {
      Rng probe(1000 + i);
      for (int round = 0; round < 400; ++round) {
        const std::uint64_t b = probe.next_u64();
        const std::size_t layer = b & 0xFF;
        slow += pgbench::detail::unit52(b) * pgbench::detail::kZigguratX[layer] < pgbench::detail::kZigguratX[layer + 1]
                    ? 0
                    : 1;
      }
    }
    CHECK(differ == 0);
    if (n >= 64) CHECK(slow > 0);  // the slow path was exercised
  }
}

TEST_CASE("rng: normal_lanes on engines in structure-of-arrays form draws what normal() draws", "[rng]") {
  for (std::size_t n : {std::size_t{1}, std::size_t{9}, std::size_t{64}, std::size_t{150}}) {
    CAPTURE(n);
    pgbench::RngLanes lanes(n + 3);  // a capacity beyond the lanes drawn
    std::vector<Rng> alone;
    for (std::size_t i = 0; i < n; ++i) {
      alone.emplace_back(9000 + i);
      lanes.set(i, Rng(9000 + i));
    }
    std::vector<double> out(n);
    int differ = 0;
    for (int round = 0; round < 400; ++round) {  // about 5 slow-path draws per lane
      pgbench::normal_lanes(lanes, n, out.data());
      for (std::size_t i = 0; i < n; ++i)
        differ += std::bit_cast<std::uint64_t>(alone[i].normal()) == std::bit_cast<std::uint64_t>(out[i]) ? 0 : 1;
    }
    // the engines end in the same states; move() carries one engine's state to another lane
    for (std::size_t i = 0; i < n; ++i) differ += lanes.get(i).next_u64() == alone[i].next_u64() ? 0 : 1;
    lanes.move(0, n);
    Rng moved = lanes.get(n);
    differ += moved.next_u64() == lanes.get(0).next_u64() ? 0 : 1;
    CHECK(differ == 0);
  }
}

TEST_CASE("rng: normal_lanes by rows draws each lane's normals row after row", "[rng]") {
  const std::size_t n = 70, rows = 3, stride = 75;  // a stride beyond the lanes drawn
  pgbench::RngLanes lanes(n);
  std::vector<Rng> alone;
  for (std::size_t i = 0; i < n; ++i) {
    alone.emplace_back(4000 + i);
    lanes.set(i, Rng(4000 + i));
  }
  std::vector<double> out(rows * stride, -7.0);
  int differ = 0;
  for (int round = 0; round < 100; ++round) {
    pgbench::normal_lanes(lanes, n, rows, stride, out.data());
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t r = 0; r < rows; ++r)
        differ += std::bit_cast<std::uint64_t>(alone[i].normal()) == std::bit_cast<std::uint64_t>(out[r * stride + i])
                      ? 0
                      : 1;
  }
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t i = n; i < stride; ++i)
      differ += out[r * stride + i] == -7.0 ? 0 : 1;  // past the lanes: untouched
  CHECK(differ == 0);
}
