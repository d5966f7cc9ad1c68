#pragma once
// Interval arithmetic with outward rounding (an Enclosure is an interval [lo, hi] known to hold
// a real value), and first-order jets over intervals: enclosures of a function's values and of
// its partial derivatives over a whole box, for the certificates of plant/settle.hpp. Every
// operation rounds to nearest (IEEE 754: within half an ulp of the exact result) and then moves
// each bound at least one ulp outward, so that the exact real result of the operation on any points of
// its operand intervals lies inside. sin and cos (glibc: within one ulp) move twice. Only
// what the certificates need: +, -, *, /, the square, sin and cos on |x| < 1.5. A bound that
// overflows or a NaN makes the interval the whole line, which no certificate accepts.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace pgbench {

namespace interval_detail {
inline constexpr double kInf = std::numeric_limits<double>::infinity();
// x moved outward by at least one ulp: a correctly rounded result lies within half an ulp of the
// exact one, and |x| 2^-51 is at least two ulps of x, of which the rounding of the sum keeps more
// than one; the absolute term covers zero and subnormal results. (std::nextafter moves exactly
// one ulp, but as a library call it cost the certificate search half its time.)
inline double up(double x) { return x + (std::abs(x) * 0x1p-51 + 0x1p-1073); }
inline double down(double x) { return x - (std::abs(x) * 0x1p-51 + 0x1p-1073); }
}  // namespace interval_detail

struct Enclosure {
  double lo = 0.0, hi = 0.0;
  constexpr Enclosure() = default;
  constexpr Enclosure(double v) : lo(v), hi(v) {}  // NOLINT: a constant is the point interval
  constexpr Enclosure(double l, double h) : lo(l), hi(h) {}
  double mid() const { return 0.5 * lo + 0.5 * hi; }
  // an upper bound on the largest distance from mid() to a point of the interval
  double rad() const {
    const double m = mid();
    return interval_detail::up(std::max(hi - m, m - lo));
  }
  double mag() const { return std::max(std::abs(lo), std::abs(hi)); }  // max |x| over the interval
  bool finite() const { return std::isfinite(lo) && std::isfinite(hi); }
};

namespace interval_detail {
// [lo, hi] moved outward by at least one ulp; the whole line when a bound is NaN
inline Enclosure widen(double lo, double hi) {
  const double l = down(lo), h = up(hi);  // up(-inf) is NaN, as is any bound from a NaN
  if (std::isnan(l) || std::isnan(h)) return {-kInf, kInf};
  return {l, h};
}
inline Enclosure hull4(double a, double b, double c, double d) {
  if (std::isnan(a) || std::isnan(b) || std::isnan(c) || std::isnan(d)) return {-kInf, kInf};
  return widen(std::min(std::min(a, b), std::min(c, d)), std::max(std::max(a, b), std::max(c, d)));
}
}  // namespace interval_detail

inline Enclosure operator+(Enclosure a, Enclosure b) { return interval_detail::widen(a.lo + b.lo, a.hi + b.hi); }
inline Enclosure operator-(Enclosure a, Enclosure b) { return interval_detail::widen(a.lo - b.hi, a.hi - b.lo); }
inline Enclosure operator-(Enclosure a) { return {-a.hi, -a.lo}; }
inline Enclosure operator*(Enclosure a, Enclosure b) {
  return interval_detail::hull4(a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi);
}
// the whole line when b contains 0
inline Enclosure operator/(Enclosure a, Enclosure b) {
  if (!(b.lo > 0.0 || b.hi < 0.0)) return {-interval_detail::kInf, interval_detail::kInf};
  return interval_detail::hull4(a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi);
}
// x^2 over the interval (tighter than a * a when it contains 0)
inline Enclosure sqr(Enclosure a) {
  const double m = a.mag(), n = (a.lo > 0.0 || a.hi < 0.0) ? std::min(std::abs(a.lo), std::abs(a.hi)) : 0.0;
  const Enclosure w = interval_detail::widen(n * n, m * m);
  return {std::max(w.lo, 0.0), w.hi};
}
// sin over an interval inside (-1.5, 1.5), where it increases; [-1, 1] elsewhere
inline Enclosure sin(Enclosure a) {
  using interval_detail::down, interval_detail::up;
  if (!(a.lo > -1.5 && a.hi < 1.5)) return {-1.0, 1.0};
  return {down(down(std::sin(a.lo))), up(up(std::sin(a.hi)))};
}
// cos over an interval inside (-1.5, 1.5): it increases below 0 and decreases above; [-1, 1] elsewhere
inline Enclosure cos(Enclosure a) {
  using interval_detail::down, interval_detail::up;
  if (!(a.lo > -1.5 && a.hi < 1.5)) return {-1.0, 1.0};
  const double cl = std::cos(a.lo), ch = std::cos(a.hi);
  const double hi = (a.lo <= 0.0 && a.hi >= 0.0) ? 1.0 : std::min(1.0, up(up(std::max(cl, ch))));
  return {down(down(std::min(cl, ch))), hi};
}

// A first-order jet over intervals: an enclosure of a function's value (v) and of its N partial
// derivatives (d) over a box of its N inputs. The rules are those of forward-mode automatic
// differentiation with every operation an interval one, so each enclosure holds at every point
// of the box at once.
template <std::size_t N>
struct Jet {
  Enclosure v;
  std::array<Enclosure, N> d{};
  constexpr Jet() = default;
  constexpr Jet(double c) : v(c) {}  // NOLINT: a constant, all partials 0
  // input i of the box, ranging over r
  static Jet input(Enclosure r, std::size_t i) {
    Jet j;
    j.v = r;
    j.d[i] = Enclosure(1.0);
    return j;
  }
};

template <std::size_t N>
Jet<N> operator+(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r;
  r.v = a.v + b.v;
  for (std::size_t i = 0; i < N; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
template <std::size_t N>
Jet<N> operator-(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r;
  r.v = a.v - b.v;
  for (std::size_t i = 0; i < N; ++i) r.d[i] = a.d[i] - b.d[i];
  return r;
}
template <std::size_t N>
Jet<N> operator-(const Jet<N>& a) {
  Jet<N> r;
  r.v = -a.v;
  for (std::size_t i = 0; i < N; ++i) r.d[i] = -a.d[i];
  return r;
}
template <std::size_t N>
Jet<N> operator*(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r;
  r.v = a.v * b.v;
  for (std::size_t i = 0; i < N; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
// a constant times a jet (the constant exact)
template <std::size_t N>
Jet<N> operator*(double c, const Jet<N>& a) {
  Jet<N> r;
  r.v = Enclosure(c) * a.v;
  for (std::size_t i = 0; i < N; ++i) r.d[i] = Enclosure(c) * a.d[i];
  return r;
}
// (a / b)' = (a' - (a / b) b') / b
template <std::size_t N>
Jet<N> operator/(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r;
  r.v = a.v / b.v;
  for (std::size_t i = 0; i < N; ++i) r.d[i] = (a.d[i] - r.v * b.d[i]) / b.v;
  return r;
}
template <std::size_t N>
Jet<N> sqr(const Jet<N>& a) {
  Jet<N> r;
  r.v = sqr(a.v);
  const Enclosure two_v = Enclosure(2.0) * a.v;
  for (std::size_t i = 0; i < N; ++i) r.d[i] = two_v * a.d[i];
  return r;
}
template <std::size_t N>
Jet<N> sin(const Jet<N>& a) {
  Jet<N> r;
  r.v = sin(a.v);
  const Enclosure c = cos(a.v);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = c * a.d[i];
  return r;
}
template <std::size_t N>
Jet<N> cos(const Jet<N>& a) {
  Jet<N> r;
  r.v = cos(a.v);
  const Enclosure ms = -sin(a.v);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = ms * a.d[i];
  return r;
}

}  // namespace pgbench
