// The two-sample tests behind `pgbench compare --mode stat`: exact values, agreement of the
// exact and approximate Mann-Whitney p-values, calibration under the null, power, Holm.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/rng.hpp"
#include "stats/hypothesis.hpp"

using Catch::Detail::Approx;

TEST_CASE("hypothesis: Mann-Whitney exact p-values of separated samples", "[hypothesis]") {
  const std::vector<double> x{1, 2, 3}, y{4, 5, 6};
  const auto r = pgbench::mann_whitney(x, y);
  CHECK(r.exact);
  CHECK(r.u == 0.0);
  // one of C(6, 3) = 20 equally likely arrangements has U = 0
  CHECK(r.p_less == Approx(1.0 / 20.0));
  CHECK(r.p_greater == Approx(1.0));
  CHECK(r.p_two_sided == Approx(0.1));
  // U = 1: arrangements with U <= 1 are 2 of 20
  const std::vector<double> x2{1, 2, 4.5}, y2{4, 5, 6};
  CHECK(pgbench::mann_whitney(x2, y2).u == 1.0);
  CHECK(pgbench::mann_whitney(x2, y2).p_less == Approx(2.0 / 20.0));
}

TEST_CASE("hypothesis: Mann-Whitney is antisymmetric in its samples", "[hypothesis]") {
  pgbench::Rng rng(7);
  std::vector<double> x, y;
  for (int i = 0; i < 12; ++i) x.push_back(rng.normal());
  for (int i = 0; i < 9; ++i) y.push_back(rng.normal() + 0.5);
  const auto a = pgbench::mann_whitney(x, y), b = pgbench::mann_whitney(y, x);
  CHECK(a.u + b.u == Approx(12.0 * 9.0));
  CHECK(a.p_less == Approx(b.p_greater));
  CHECK(a.p_greater == Approx(b.p_less));
}

TEST_CASE("hypothesis: the normal approximation agrees with the exact distribution at n = 20", "[hypothesis]") {
  pgbench::Rng rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> x, y;
    for (int i = 0; i < 20; ++i) x.push_back(rng.normal());
    for (int i = 0; i < 20; ++i) y.push_back(rng.normal() + 0.4);
    const auto exact = pgbench::mann_whitney(x, y);
    REQUIRE(exact.exact);
    // a tie inside x between two neighbours in the pooled order leaves U unchanged but forces
    // the normal approximation; its p-value must be close to the exact one
    std::vector<std::pair<double, int>> pooled;
    for (std::size_t i = 0; i < x.size(); ++i) pooled.emplace_back(x[i], static_cast<int>(i));
    for (double v : y) pooled.emplace_back(v, -1);
    std::sort(pooled.begin(), pooled.end());
    std::vector<double> xt = x;
    for (std::size_t k = 0; k + 1 < pooled.size(); ++k)
      if (pooled[k].second >= 0 && pooled[k + 1].second >= 0) {
        xt[static_cast<std::size_t>(pooled[k + 1].second)] = pooled[k].first;
        break;
      }
    const auto approx = pgbench::mann_whitney(xt, y);
    REQUIRE_FALSE(approx.exact);
    CHECK(approx.u == exact.u);
    CHECK(std::abs(approx.p_less - exact.p_less) < 0.01);
  }
}

TEST_CASE("hypothesis: all values tied give no evidence", "[hypothesis]") {
  const std::vector<double> x(10, 350.0), y(10, 350.0);
  const auto r = pgbench::mann_whitney(x, y);
  CHECK(r.p_less == 1.0);
  CHECK(r.p_greater == 1.0);
}

TEST_CASE("hypothesis: infinite values rank as extremes", "[hypothesis]") {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> x{-inf, -inf, -inf, -inf, -inf}, y{-1, -2, -3, -4, -5};
  CHECK(pgbench::mann_whitney(x, y).p_less < 0.01);
}

TEST_CASE("hypothesis: one-sided Mann-Whitney holds its level under the null", "[hypothesis]") {
  pgbench::Rng rng(11);
  int rejections = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x, y;
    for (int i = 0; i < 10; ++i) x.push_back(rng.normal());
    for (int i = 0; i < 10; ++i) y.push_back(rng.normal());
    rejections += pgbench::mann_whitney(x, y).p_less < 0.05 ? 1 : 0;
  }
  const double rate = static_cast<double>(rejections) / trials;
  // the exact test is conservative (discrete): its size is at most 0.05, here about 0.043
  CHECK(rate <= 0.06);
  CHECK(rate >= 0.03);
}

TEST_CASE("hypothesis: Mann-Whitney detects a shift of one standard deviation at n = 20", "[hypothesis]") {
  pgbench::Rng rng(5);
  int detected = 0;
  for (int t = 0; t < 500; ++t) {
    std::vector<double> x, y;
    for (int i = 0; i < 20; ++i) x.push_back(rng.normal() - 1.0);
    for (int i = 0; i < 20; ++i) y.push_back(rng.normal());
    detected += pgbench::mann_whitney(x, y).p_less < 0.05 ? 1 : 0;
  }
  // the power of the t-test here is about 0.93; Mann-Whitney's efficiency is 0.955
  CHECK(detected > 0.85 * 500);
}

TEST_CASE("hypothesis: Holm's adjustment by hand", "[hypothesis]") {
  const std::vector<double> p{0.01, 0.04, 0.03, 0.005};
  const auto a = pgbench::holm_adjust(p);
  // sorted: 0.005 * 4 = 0.02, 0.01 * 3 = 0.03, 0.03 * 2 = 0.06, then max(0.06, 0.04 * 1)
  CHECK(a[3] == Approx(0.02));
  CHECK(a[0] == Approx(0.03));
  CHECK(a[2] == Approx(0.06));
  CHECK(a[1] == Approx(0.06));
  const std::vector<double> big{0.9, 0.8};
  CHECK(pgbench::holm_adjust(big)[0] == 1.0);
}

TEST_CASE("hypothesis: bootstrap interval of a mean difference", "[hypothesis]") {
  const std::vector<double> two(5, 2.0), one(7, 1.0);
  const auto c = pgbench::bootstrap_mean_difference_ci(two, one, 0.95, 1000, 1);
  CHECK(c.lo == 1.0);
  CHECK(c.hi == 1.0);
  pgbench::Rng rng(9);
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) x.push_back(rng.normal() + 3.0);
  for (int i = 0; i < 40; ++i) y.push_back(rng.normal());
  const auto d = pgbench::bootstrap_mean_difference_ci(x, y, 0.95, 4000, 2);
  CHECK(d.lo < 3.0);
  CHECK(d.hi > 3.0);
  // width about 2 * 1.96 * sqrt(2 / 40) = 0.88
  CHECK(d.hi - d.lo == Approx(0.88).epsilon(0.25));
  CHECK(pgbench::bootstrap_mean_difference_ci(x, y, 0.95, 4000, 2).lo == d.lo);  // deterministic
}

TEST_CASE("hypothesis: Wilcoxon signed-rank exact p-values by hand, with ties and zeros", "[hypothesis]") {
  // five positive differences: W+ = 15 is the largest of the 2^5 sign assignments
  const std::vector<double> x{1, 2, 3, 4, 5}, y(5, 0.0);
  const auto r = pgbench::wilcoxon_signed_rank(x, y);
  CHECK(r.exact);
  CHECK(r.n == 5);
  CHECK(r.w_plus == 15.0);
  CHECK(r.p_greater == Approx(1.0 / 32.0));
  CHECK(r.p_less == 1.0);
  // d = (1, 1, -2, 0): the zero is dropped, |d| ranks 1.5, 1.5, 3; W+ = 3. The 8 sums of the
  // positive ranks are 0, 1.5, 1.5, 3, 3, 4.5, 4.5, 6: P(W+ >= 3) = 5/8 = P(W+ <= 3)
  const std::vector<double> a{1, 1, -2, 5}, b{0, 0, 0, 5};
  const auto t = pgbench::wilcoxon_signed_rank(a, b);
  CHECK(t.n == 3);
  CHECK(t.w_plus == 3.0);
  CHECK(t.p_greater == Approx(5.0 / 8.0));
  CHECK(t.p_less == Approx(5.0 / 8.0));
  // swapping the samples mirrors the test
  const auto s = pgbench::wilcoxon_signed_rank(b, a);
  CHECK(s.p_greater == Approx(t.p_less));
  // every pair tied: no evidence either way
  const auto z = pgbench::wilcoxon_signed_rank(b, b);
  CHECK(z.n == 0);
  CHECK(z.p_greater == 1.0);
  CHECK(z.p_less == 1.0);
}

TEST_CASE("hypothesis: the signed-rank normal approximation agrees with the exact tail at n = 51 to 60",
          "[hypothesis]") {
  // the exact null distribution of W+ without ties, counted here independently of the library:
  // the number of subsets of the ranks 1..n with each sum (2^60 fits in 64 bits)
  const auto exact_p_greater = [](std::size_t n, double w) {
    std::vector<std::uint64_t> count(n * (n + 1) / 2 + 1, 0);
    count[0] = 1;
    for (std::size_t r = 1; r <= n; ++r)
      for (std::size_t s = count.size() - 1; s >= r; --s) count[s] += count[s - r];
    long double tail = 0.0L;
    for (std::size_t s = 0; s < count.size(); ++s)
      if (static_cast<double>(s) >= w) tail += static_cast<long double>(count[s]);
    return static_cast<double>(tail / std::ldexp(1.0L, static_cast<int>(n)));
  };
  pgbench::Rng rng(3);
  double worst = 0.0;
  for (std::size_t n = 51; n <= 60; ++n)
    for (int t = 0; t < 4; ++t) {
      std::vector<double> x, y(n, 0.0);
      for (std::size_t i = 0; i < n; ++i) x.push_back(rng.normal() + 0.1 * t);  // no ties, no zeros
      const auto approx = pgbench::wilcoxon_signed_rank(x, y);
      REQUIRE_FALSE(approx.exact);
      REQUIRE(approx.n == n);
      const double exact = exact_p_greater(n, approx.w_plus);
      INFO("n = " << n << ", W+ = " << approx.w_plus << ": exact " << exact << ", normal " << approx.p_greater);
      CHECK(approx.p_greater == Approx(exact).margin(0.002));
      worst = std::max(worst, std::abs(approx.p_greater - exact));
    }
  CHECK(worst > 0.0);  // they are two computations, not one
}

TEST_CASE("hypothesis: one-sided Wilcoxon signed-rank holds its level under the null", "[hypothesis]") {
  pgbench::Rng rng(17);
  int rejections = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x, y;
    for (int i = 0; i < 10; ++i) {
      const double shared = 5.0 * rng.normal();  // the pair's common part (same seed)
      x.push_back(shared + rng.normal());
      y.push_back(shared + rng.normal());
    }
    rejections += pgbench::wilcoxon_signed_rank(x, y).p_less < 0.05 ? 1 : 0;
  }
  const double rate = static_cast<double>(rejections) / trials;
  // exact and discrete: the size at n = 10 is P(W+ <= 10) = 0.042
  CHECK(rate <= 0.06);
  CHECK(rate >= 0.03);
}

TEST_CASE("hypothesis: pairing finds a shift that the unpaired test misses when pairs share most variance",
          "[hypothesis]") {
  // 10 pairs whose common part (the seed's initial controller and test set) varies 5 times more
  // than the shift: the signed-rank test sees the shift, Mann-Whitney hardly does
  pgbench::Rng rng(23);
  int paired = 0, unpaired = 0;
  const int trials = 500;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x, y;
    for (int i = 0; i < 10; ++i) {
      const double shared = 5.0 * rng.normal();
      x.push_back(shared - 1.0 + 0.5 * rng.normal());
      y.push_back(shared + 0.5 * rng.normal());
    }
    paired += pgbench::wilcoxon_signed_rank(x, y).p_less < 0.05 ? 1 : 0;
    unpaired += pgbench::mann_whitney(x, y).p_less < 0.05 ? 1 : 0;
  }
  // the paired t-test's power here (d/sd = 1/0.71, n = 10) is about 0.99
  CHECK(paired > 0.9 * trials);
  CHECK(unpaired < 0.3 * trials);
}

TEST_CASE("hypothesis: paired bootstrap interval of the mean difference", "[hypothesis]") {
  const std::vector<double> x{10, 20, 30, 40}, y{9, 19, 29, 39};
  const auto ci = pgbench::bootstrap_paired_mean_difference_ci(x, y, 0.95, 1000, 1);
  // every difference is 1: every resample's mean is 1
  CHECK(ci.lo == Approx(1.0));
  CHECK(ci.hi == Approx(1.0));
}
