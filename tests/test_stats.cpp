// Tests of stats/: mean and standard deviation, the percentile bootstrap interval of the mean,
// and the learning-curve statistics and summary (initial, best, episodes to -120 / -80).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/rng.hpp"
#include "stats/stats.hpp"

using pgbench::CurvePoint;
using pgbench::Interval;

namespace {

std::vector<double> normal_sample(std::size_t n, double mu, double sd, std::uint64_t seed) {
  pgbench::Rng rng(seed);
  std::vector<double> x(n);
  for (auto& v : x) v = rng.normal(mu, sd);
  return x;
}

CurvePoint point(int episode, double mean) {
  CurvePoint c;
  c.episode = episode;
  c.mean = mean;
  c.n = 1;
  return c;
}

double width(const Interval& i) { return i.hi - i.lo; }

}  // namespace

// --- mean, stddev ----------------------------------------------------------------------------

// the cart-pole's levels, as a plant declares them
const std::vector<pgbench::Level> kLevels{pgbench::absolute_level(-120.0), pgbench::absolute_level(-80.0)};

TEST_CASE("stats: mean and sample standard deviation of known data", "[stats]") {
  // sum 40, mean 5; squared deviations 9+1+1+1+0+0+4+16 = 32; sample variance 32/7
  const std::vector<double> x{2, 4, 4, 4, 5, 5, 7, 9};
  CHECK(pgbench::mean(x) == 5.0);
  CHECK(pgbench::stddev(x) == Approx(std::sqrt(32.0 / 7.0)).epsilon(1e-14));

  // mean -2; deviations -1, 1; sample variance (1 + 1) / 1 = 2
  const std::vector<double> y{-3.0, -1.0};
  CHECK(pgbench::mean(y) == -2.0);
  CHECK(pgbench::stddev(y) == Approx(std::sqrt(2.0)).epsilon(1e-14));

  // constant data
  const std::vector<double> c{-120.0, -120.0, -120.0};
  CHECK(pgbench::mean(c) == -120.0);
  CHECK(pgbench::stddev(c) == 0.0);
}

TEST_CASE("stats: stddev is 0 for fewer than two values", "[stats]") {
  const std::vector<double> one{42.0};
  CHECK(pgbench::mean(one) == 42.0);
  CHECK(pgbench::stddev(one) == 0.0);
  const std::vector<double> none;
  CHECK(pgbench::stddev(none) == 0.0);
}

// --- bootstrap -------------------------------------------------------------------------------

TEST_CASE("stats: the bootstrap interval contains the sample mean", "[stats]") {
  const auto x = normal_sample(60, -200.0, 40.0, 11);
  const double m = pgbench::mean(x);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Interval ci = pgbench::bootstrap_mean_ci(x, 0.95, 2000, seed);
    INFO("seed " << seed << ": [" << ci.lo << ", " << ci.hi << "], mean " << m);
    CHECK(ci.lo < m);
    CHECK(m < ci.hi);
  }
  // skewed data too: 1 x 100 and 9 x 0, mean 10
  const std::vector<double> skewed{100, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const Interval s = pgbench::bootstrap_mean_ci(skewed, 0.95, 2000, 5);
  CHECK(s.lo <= 10.0);
  CHECK(10.0 <= s.hi);
  CHECK(s.lo >= 0.0);
  CHECK(s.hi <= 100.0);
}

TEST_CASE("stats: the bootstrap interval is deterministic for a fixed seed", "[stats]") {
  const auto x = normal_sample(30, 0.0, 1.0, 7);
  const Interval a = pgbench::bootstrap_mean_ci(x, 0.95, 1000, 99);
  const Interval b = pgbench::bootstrap_mean_ci(x, 0.95, 1000, 99);
  CHECK(a.lo == b.lo);
  CHECK(a.hi == b.hi);
  const Interval c = pgbench::bootstrap_mean_ci(x, 0.95, 1000, 100);
  CHECK((c.lo != a.lo || c.hi != a.hi));
}

TEST_CASE("stats: the bootstrap interval narrows with more data and a lower level", "[stats]") {
  const auto small = normal_sample(25, 5.0, 2.0, 21);
  const auto large = normal_sample(2500, 5.0, 2.0, 22);
  const Interval ws = pgbench::bootstrap_mean_ci(small, 0.95, 2000, 1);
  const Interval wl = pgbench::bootstrap_mean_ci(large, 0.95, 2000, 1);
  INFO("n=25: " << width(ws) << ", n=2500: " << width(wl));
  // the width scales like 1/sqrt(n): about 10x narrower with 100x the data
  CHECK(width(wl) < width(ws) / 5.0);
  CHECK(width(wl) > width(ws) / 20.0);

  const Interval l50 = pgbench::bootstrap_mean_ci(small, 0.5, 2000, 1);
  CHECK(width(l50) < width(ws));
  CHECK(width(l50) > 0.0);
}

TEST_CASE("stats: the bootstrap 95% interval of normal data has the normal-theory width", "[stats]") {
  // half width ~ 1.96 sd / sqrt(n) (the bootstrap uses the plug-in sd, a factor sqrt((n-1)/n))
  for (std::uint64_t seed : {31u, 32u, 33u}) {
    const std::size_t n = 400;
    const auto x = normal_sample(n, -150.0, 30.0, seed);
    const double m = pgbench::mean(x), sd = pgbench::stddev(x);
    const Interval ci = pgbench::bootstrap_mean_ci(x, 0.95, 4000, seed + 1000);
    const double expected = 1.96 * sd / std::sqrt(static_cast<double>(n));
    const double half = 0.5 * width(ci);
    INFO("seed " << seed << ": half width " << half << ", 1.96 sd/sqrt(n) " << expected);
    CHECK(half > 0.75 * expected);
    CHECK(half < 1.25 * expected);
    // and roughly centred on the sample mean
    CHECK(std::abs(0.5 * (ci.lo + ci.hi) - m) < 0.25 * expected);
  }
}

TEST_CASE("stats: the bootstrap interval of one value is that value", "[stats]") {
  const std::vector<double> one{-77.5};
  const Interval ci = pgbench::bootstrap_mean_ci(one, 0.95, 100, 1);
  CHECK(ci.lo == -77.5);
  CHECK(ci.hi == -77.5);
}

// --- learning curves -------------------------------------------------------------------------

TEST_CASE("stats: curve_statistics on a hand-made set of runs", "[stats]") {
  const std::vector<int> episodes{0, 50, 100, 150};
  // three repeats x four evaluation points
  const std::vector<std::vector<double>> values{
      {-400.0, -200.0, -120.0, -90.0},
      {-300.0, -100.0, -120.0, -60.0},
      {-200.0, -150.0, -120.0, -90.0},
  };
  const auto curve = pgbench::curve_statistics(episodes, values, 1);
  REQUIRE(curve.size() == 4);
  for (std::size_t p = 0; p < 4; ++p) {
    CHECK(curve[p].episode == episodes[p]);
    CHECK(curve[p].n == 3);
  }
  // means: -900/3, -450/3, -360/3, -240/3
  CHECK(curve[0].mean == -300.0);
  CHECK(curve[1].mean == -150.0);
  CHECK(curve[2].mean == -120.0);
  CHECK(curve[3].mean == -80.0);
  // sd of (-400, -300, -200): deviations -100, 0, 100, variance 20000/2 = 10000
  CHECK(curve[0].std == Approx(100.0).epsilon(1e-14));
  // sd of (-200, -100, -150): deviations -50, 50, 0, variance 5000/2 = 2500
  CHECK(curve[1].std == Approx(50.0).epsilon(1e-14));
  CHECK(curve[2].std == 0.0);
  // the interval lies within the range of the data and contains the mean
  CHECK(curve[0].ci95.lo >= -400.0);
  CHECK(curve[0].ci95.hi <= -200.0);
  for (const auto& c : curve) {
    CHECK(c.ci95.lo <= c.mean);
    CHECK(c.mean <= c.ci95.hi);
  }
  // identical values: a degenerate interval
  CHECK(curve[2].ci95.lo == -120.0);
  CHECK(curve[2].ci95.hi == -120.0);
  // deterministic in the seed
  const auto again = pgbench::curve_statistics(episodes, values, 1);
  CHECK(again[0].ci95.lo == curve[0].ci95.lo);
  CHECK(again[1].ci95.hi == curve[1].ci95.hi);

  const auto s = pgbench::summarize(curve, kLevels);
  CHECK(s.initial == -300.0);
  CHECK(s.best == -80.0);
  CHECK(s.best_episode == 150);
  REQUIRE(s.reached[0].episode.has_value());
  CHECK(*s.reached[0].episode == 100);  // the mean is exactly -120 at episode 100: reaching counts
  REQUIRE(s.reached[1].episode.has_value());
  CHECK(*s.reached[1].episode == 150);  // exactly -80 at episode 150
}

TEST_CASE("stats: summarize takes the best point, not the last", "[stats]") {
  const std::vector<CurvePoint> curve{point(0, -300.0), point(50, -70.0), point(100, -110.0), point(150, -250.0)};
  const auto s = pgbench::summarize(curve, kLevels);
  CHECK(s.initial == -300.0);
  CHECK(s.best == -70.0);
  CHECK(s.best_episode == 50);
  // both levels are first reached at episode 50, although the curve falls back below them
  REQUIRE(s.reached[0].episode.has_value());
  CHECK(*s.reached[0].episode == 50);
  REQUIRE(s.reached[1].episode.has_value());
  CHECK(*s.reached[1].episode == 50);
}

TEST_CASE("stats: levels never reached are nullopt", "[stats]") {
  const std::vector<CurvePoint> low{point(0, -400.0), point(50, -300.0), point(100, -120.0001)};
  const auto s = pgbench::summarize(low, kLevels);
  CHECK(s.initial == -400.0);
  CHECK(s.best == -120.0001);
  CHECK(s.best_episode == 100);
  CHECK_FALSE(s.reached[0].episode.has_value());
  CHECK_FALSE(s.reached[1].episode.has_value());

  const std::vector<CurvePoint> mid{point(0, -400.0), point(50, -119.5), point(100, -80.5)};
  const auto m = pgbench::summarize(mid, kLevels);
  REQUIRE(m.reached[0].episode.has_value());
  CHECK(*m.reached[0].episode == 50);
  CHECK_FALSE(m.reached[1].episode.has_value());
}

TEST_CASE("stats: first_reaching returns the first episode at or above the level", "[stats]") {
  const std::vector<CurvePoint> curve{point(0, -500.0), point(10, -200.0), point(20, -150.0), point(30, -100.0)};
  CHECK(pgbench::first_reaching(curve, -1000.0) == std::optional<int>(0));
  CHECK(pgbench::first_reaching(curve, -200.0) == std::optional<int>(10));
  CHECK(pgbench::first_reaching(curve, -199.999) == std::optional<int>(20));
  CHECK(pgbench::first_reaching(curve, -100.0) == std::optional<int>(30));
  CHECK_FALSE(pgbench::first_reaching(curve, -99.999).has_value());
  CHECK_FALSE(pgbench::first_reaching({}, -120.0).has_value());
}

TEST_CASE("stats: levels keep their names and order, and a name is a number's text or a plain word", "[stats]") {
  const std::vector<CurvePoint> curve{point(0, -30.0), point(10, -12.0), point(20, -11.6)};
  // the LQR's levels are relative to J* (here 11.5): -1.1 J* = -12.65 and -1.01 J* = -11.615
  const std::vector<pgbench::Level> lqr{{"gap_0.1", -12.65}, {"gap_0.01", -11.615}};
  const auto s = pgbench::summarize(curve, lqr);
  REQUIRE(s.reached.size() == 2);
  CHECK(s.reached[0].name == "gap_0.1");
  CHECK(s.reached[0].episode == std::optional<int>(10));
  CHECK(s.reached[1].name == "gap_0.01");
  CHECK(s.reached[1].episode == std::optional<int>(20));
  CHECK(pgbench::summarize(curve, {}).reached.empty());
  CHECK(pgbench::absolute_level(-120.0).name == "-120");
  CHECK(pgbench::absolute_level(-3.1).name == "-3.1");
  CHECK(pgbench::level_value("-120") == std::optional<double>(-120.0));
  CHECK_FALSE(pgbench::level_value("gap_0.1").has_value());
  CHECK_FALSE(pgbench::level_value("inf").has_value());
  CHECK(pgbench::level_header("-120") == "> -120");
  CHECK(pgbench::level_header("gap_0.1") == "gap_0.1");
  CHECK(pgbench::level_name_problem("gap_0.01").empty());
  CHECK_FALSE(pgbench::level_name_problem("").empty());
  CHECK_FALSE(pgbench::level_name_problem("a,b").empty());
  CHECK_FALSE(pgbench::level_name_problem(std::string(33, 'a')).empty());
}
