// The batched cart-pole kernel: one control interval for many episodes in structure-of-arrays
// form, written so that GCC vectorises the loop over lanes (AVX-512, AVX2 or SSE2, chosen at
// run time by function multiversioning). It evaluates the expressions of the scalar reference
// (cart_pole.cpp) in the same order; only sin and cos differ (sincos_poly, <= 1 ulp). The
// project builds with -ffp-contract=off, so every clone rounds alike: results do not depend
// on the instruction set.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/simd.hpp"
#include "plant/cart_pole.hpp"
#include "plant/sincos.hpp"

namespace pgbench {

namespace {

struct Consts {
  double g, m, ml, l43m, h, h2, h6;
};

// Three tiers of sin/cos, each bit-identical to the next inside its range (kMax): the vector
// loop first runs without argument reduction; if some stage angle left |x| <= kSinCosSmall (a
// falling pole), it reruns with the reduction; a lane past kSinCosMax is redone in scalar.
struct SmallSinCos {
  static constexpr double kMax = kSinCosSmall;
  static void eval(double x, double& s, double& c) { sincos_small(x, s, c); }
};
struct PolySinCos {
  static constexpr double kMax = kSinCosMax;
  static void eval(double x, double& s, double& c) { sincos_poly(x, s, c); }
};
struct AnySinCos {
  static constexpr double kMax = std::numeric_limits<double>::infinity();
  static void eval(double x, double& s, double& c) {
    if (std::abs(x) <= kSinCosMax) {
      sincos_poly(x, s, c);
    } else {
      s = std::sin(x);
      c = std::cos(x);
    }
  }
};

// cart_pole_derivative, term by term; returns (ddth, ddx), the other two are (dth, dx)
template <class SC>
[[gnu::always_inline]] inline void accel(const Consts& k, double th, double dth, double f, double& ddth, double& ddx) {
  double s = 0.0, c = 0.0;
  SC::eval(th, s, c);
  ddth = (k.g * s * k.m - (f + k.ml * dth * dth * s) * c) / (k.l43m - k.ml * c * c);
  ddx = (f - k.ml * (ddth * c - dth * dth * s)) / k.m;
}

// One RK4 step of one lane (cart_pole_rk4, term by term). Returns whether every stage angle
// was inside the range of SC (SC::kMax; meaningful for SmallSinCos and PolySinCos).
template <class SC>
[[gnu::always_inline]] inline bool rk4_lane(const Consts& k, double& th, double& dth, double& x, double& dx, double f) {
  double a1 = 0.0, b1 = 0.0, a2 = 0.0, b2 = 0.0, a3 = 0.0, b3 = 0.0, a4 = 0.0, b4 = 0.0;
  accel<SC>(k, th, dth, f, a1, b1);
  const double th2 = th + k.h2 * dth, dth2 = dth + k.h2 * a1, dx2 = dx + k.h2 * b1;
  accel<SC>(k, th2, dth2, f, a2, b2);
  const double th3 = th + k.h2 * dth2, dth3 = dth + k.h2 * a2, dx3 = dx + k.h2 * b2;
  accel<SC>(k, th3, dth3, f, a3, b3);
  const double th4 = th + k.h * dth3, dth4 = dth + k.h * a3, dx4 = dx + k.h * b3;
  accel<SC>(k, th4, dth4, f, a4, b4);
  // without short-circuit branches, which would keep the loop from vectorising
  constexpr double kMax = SC::kMax;
  const bool in_range =
      (std::abs(th) <= kMax) & (std::abs(th2) <= kMax) & (std::abs(th3) <= kMax) & (std::abs(th4) <= kMax);
  // the position's stages: x + h k_i with k_i = dx_i
  const double nth = th + k.h6 * (dth + 2.0 * dth2 + 2.0 * dth3 + dth4);
  const double ndth = dth + k.h6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  const double nx = x + k.h6 * (dx + 2.0 * dx2 + 2.0 * dx3 + dx4);
  const double ndx = dx + k.h6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
  th = nth;
  dth = ndth;
  x = nx;
  dx = ndx;
  return in_range;
}

constexpr std::size_t kChunk = 64;

constexpr std::size_t kPad = 8;  // lanes of the widest vector (AVX-512)

// One RK4 step for lanes [0, n), n <= kChunk, in place. The lanes are copied into local
// arrays padded to a multiple of kPad, so that the vector loop has no scalar remainder; lanes
// whose angle left the range of the polynomials are redone in tiers (see SmallSinCos).
// GCC cannot see that the padded loop writes a1..v1 up to n >= the copied range
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// (no-tree-loop-distribute-patterns: the copies stay loops, not memcpy calls for a few lanes)
PGBENCH_SIMD_CLONES __attribute__((optimize("no-tree-loop-distribute-patterns"))) void rk4_chunk(
    const Consts& kc, std::size_t n, double* __restrict a, double* __restrict w, double* __restrict p,
    double* __restrict v, const double* __restrict f) {
  const Consts k = kc;
  alignas(64) double a0[kChunk], w0[kChunk], p0[kChunk], v0[kChunk], f0[kChunk];
  alignas(64) double a1[kChunk], w1[kChunk], p1[kChunk], v1[kChunk];
  const std::size_t padded = (n + kPad - 1) / kPad * kPad;
  for (std::size_t i = 0; i < padded; ++i) {
    const bool in = i < n;
    a0[i] = in ? a[i] : 0.0;
    w0[i] = in ? w[i] : 0.0;
    p0[i] = in ? p[i] : 0.0;
    v0[i] = in ? v[i] : 0.0;
    f0[i] = in ? f[i] : 0.0;
  }
  std::uint64_t out_of_range = 0;
  for (std::size_t i = 0; i < padded; ++i) {
    double th = a0[i], dth = w0[i], x = p0[i], dx = v0[i];
    out_of_range |= static_cast<std::uint64_t>(!rk4_lane<SmallSinCos>(k, th, dth, x, dx, f0[i]));
    a1[i] = th;
    w1[i] = dth;
    p1[i] = x;
    v1[i] = dx;
  }
  if (out_of_range != 0) {  // some stage angle past kSinCosSmall: the vector loop with reduction
    out_of_range = 0;
    for (std::size_t i = 0; i < padded; ++i) {
      double th = a0[i], dth = w0[i], x = p0[i], dx = v0[i];
      out_of_range |= static_cast<std::uint64_t>(!rk4_lane<PolySinCos>(k, th, dth, x, dx, f0[i]));
      a1[i] = th;
      w1[i] = dth;
      p1[i] = x;
      v1[i] = dx;
    }
  }
  if (out_of_range != 0) {  // some stage angle past kSinCosMax (or not finite): those lanes in scalar
    for (std::size_t i = 0; i < n; ++i) {
      double th = a0[i], dth = w0[i], x = p0[i], dx = v0[i];
      if (rk4_lane<PolySinCos>(k, th, dth, x, dx, f0[i])) continue;
      th = a0[i];
      dth = w0[i];
      x = p0[i];
      dx = v0[i];
      rk4_lane<AnySinCos>(k, th, dth, x, dx, f0[i]);
      a1[i] = th;
      w1[i] = dth;
      p1[i] = x;
      v1[i] = dx;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = a1[i];
    w[i] = w1[i];
    p[i] = p1[i];
    v[i] = v1[i];
  }
}
#pragma GCC diagnostic pop

}  // namespace

void cart_pole_step_lanes(const PlantConfig& p, std::size_t n, double* angle, double* omega, double* pos, double* vel,
                          const double* force) {
  Consts k{};
  k.g = p.gravity;
  k.m = p.mass_cart + p.mass_pole;
  k.ml = p.mass_pole * p.half_length;
  k.l43m = 4.0 / 3.0 * p.half_length * k.m;
  k.h = p.dt / p.rk4_substeps;
  k.h2 = 0.5 * k.h;
  k.h6 = k.h / 6.0;
  for (int sub = 0; sub < p.rk4_substeps; ++sub)
    for (std::size_t j = 0; j < n; j += kChunk)
      rk4_chunk(k, std::min(kChunk, n - j), angle + j, omega + j, pos + j, vel + j, force + j);
}

}  // namespace pgbench
