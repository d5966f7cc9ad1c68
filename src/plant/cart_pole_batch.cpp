// The batched cart-pole kernel: one control interval for many episodes in structure-of-arrays
// form, written so that GCC vectorises the loop over lanes (AVX-512 or AVX2 with FMA, chosen at
// run time by function multiversioning; the portable clone runs it in scalar, src/core/simd.hpp). It integrates the
// equations of the scalar reference (cart_pole.cpp), rearranged for a short dependency chain (the loop is bound by
// latency, not by arithmetic) and written in explicit fused multiply-adds, with sincos_poly for sin and cos. std::fma
// rounds once by definition, on every CPU (a hardware FMA in the x86-64-v3/v4 clones, glibc's correctly rounded fma()
// in the portable one), and the project builds with -ffp-contract=off, so no other contraction happens: results do not
// depend on the instruction set. docs/performance.md gives the tolerance against the reference.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/simd.hpp"
#include "plant/cart_pole.hpp"
#include "plant/sincos.hpp"

namespace pgbench {

namespace {

struct Consts {
  double gm, inv_m, ml, ml_m, l43m, h, h2, h6, h2h2, hh2;
};

// Three tiers of sin/cos, each bit-identical to the next inside its range (kMax): the vector
// loop first runs without argument reduction; if some stage angle left |x| <= kSinCosSmall (a
// falling pole), it reruns with the reduction; a lane past kSinCosMax is redone in scalar.
struct SmallSinCos {
  static constexpr double kMax = kSinCosSmall;
  [[gnu::always_inline]] static void eval(double x, double& s, double& c) { sincos_small(x, s, c); }
};
struct PolySinCos {
  static constexpr double kMax = kSinCosMax;
  [[gnu::always_inline]] static void eval(double x, double& s, double& c) { sincos_poly(x, s, c); }
};
struct AnySinCos {
  static constexpr double kMax = std::numeric_limits<double>::infinity();
  [[gnu::always_inline]] static void eval(double x, double& s, double& c) {
    if (std::abs(x) <= kSinCosMax) {
      sincos_poly(x, s, c);
    } else {
      s = std::sin(x);
      c = std::cos(x);
    }
  }
};

// cart_pole_derivative's accelerations (ddth, ddx); the other two derivatives are (dth, dx).
// fm = F / m. The numerator is sin (g m - ml dth^2 cos) - F cos, so that it waits for sin
// and cos only once each.
template <class SC>
[[gnu::always_inline]] inline void accel(const Consts& k, double th, double dth, double f, double fm, double& ddth,
                                         double& ddx) {
  double s = 0.0, c = 0.0;
  SC::eval(th, s, c);
  const double q = dth * dth, u = q * s;              // dth^2, dth^2 sin
  const double a = std::fma(-k.ml * q, c, k.gm);      // g m - ml dth^2 cos
  const double num = std::fma(s, a, -(f * c));        // g m sin - (F + ml dth^2 sin) cos
  const double den = std::fma(-k.ml * c, c, k.l43m);  // (4/3) l m - ml cos^2
  ddth = num / den;
  ddx = std::fma(-k.ml_m, std::fma(ddth, c, -u), fm);  // (F - ml (ddth cos - dth^2 sin)) / m
}

// One RK4 step of one lane (cart_pole_rk4 with the stages rearranged). Returns whether every stage angle
// was inside the range of SC (SC::kMax; meaningful for SmallSinCos and PolySinCos).
template <class SC>
[[gnu::always_inline]] inline bool rk4_lane(const Consts& k, double& th, double& dth, double& x, double& dx, double f) {
  double a1 = 0.0, b1 = 0.0, a2 = 0.0, b2 = 0.0, a3 = 0.0, b3 = 0.0, a4 = 0.0, b4 = 0.0;
  const double fm = f * k.inv_m;
  accel<SC>(k, th, dth, f, fm, a1, b1);
  // th3 = th + (h/2) dth2 = th2 + (h/2)^2 a1 and th4 = th + h dth3 = (th + h dth) + h (h/2) a2:
  // one fma on the previous stage's acceleration
  const double dth2 = std::fma(k.h2, a1, dth), dx2 = std::fma(k.h2, b1, dx);
  const double th2 = std::fma(k.h2, dth, th), th3 = std::fma(k.h2h2, a1, th2);
  accel<SC>(k, th2, dth2, f, fm, a2, b2);
  const double dth3 = std::fma(k.h2, a2, dth), dx3 = std::fma(k.h2, b2, dx);
  accel<SC>(k, th3, dth3, f, fm, a3, b3);
  const double th4 = std::fma(k.hh2, a2, std::fma(k.h, dth, th));
  const double dth4 = std::fma(k.h, a3, dth), dx4 = std::fma(k.h, b3, dx);
  accel<SC>(k, th4, dth4, f, fm, a4, b4);
  // without short-circuit branches, which would keep the loop from vectorising
  constexpr double kMax = SC::kMax;
  const bool in_range =
      (std::abs(th) <= kMax) & (std::abs(th2) <= kMax) & (std::abs(th3) <= kMax) & (std::abs(th4) <= kMax);
  // the position's stages: x + h k_i with k_i = dx_i
  const double nth = std::fma(k.h6, std::fma(2.0, dth2 + dth3, dth + dth4), th);
  const double ndth = std::fma(k.h6, std::fma(2.0, a2 + a3, a1 + a4), dth);
  const double nx = std::fma(k.h6, std::fma(2.0, dx2 + dx3, dx + dx4), x);
  const double ndx = std::fma(k.h6, std::fma(2.0, b2 + b3, b1 + b4), dx);
  th = nth;
  dth = ndth;
  x = nx;
  dx = ndx;
  return in_range;
}

constexpr std::size_t kChunk = 64;

constexpr std::size_t kPad = 8;  // lanes of the widest vector (AVX-512)

// One vector pass of rk4_lane<SC> over lanes [0, padded) from (a0..f0) into (a1..v1); returns
// nonzero if some lane left the range of SC.
template <class SC>
[[gnu::always_inline]] inline std::uint64_t rk4_pass(const Consts& k, std::size_t padded, const double* __restrict a0,
                                                     const double* __restrict w0, const double* __restrict p0,
                                                     const double* __restrict v0, const double* __restrict f0,
                                                     double* __restrict a1, double* __restrict w1,
                                                     double* __restrict p1, double* __restrict v1) {
  std::uint64_t out_of_range = 0;
  for (std::size_t i = 0; i < padded; ++i) {
    double th = a0[i], dth = w0[i], x = p0[i], dx = v0[i];
    out_of_range |= static_cast<std::uint64_t>(!rk4_lane<SC>(k, th, dth, x, dx, f0[i]));
    a1[i] = th;
    w1[i] = dth;
    p1[i] = x;
    v1[i] = dx;
  }
  return out_of_range;
}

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
  std::uint64_t out_of_range = rk4_pass<SmallSinCos>(k, padded, a0, w0, p0, v0, f0, a1, w1, p1, v1);
  // some stage angle past kSinCosSmall: the vector loop again, with the reduction
  if (out_of_range != 0) out_of_range = rk4_pass<PolySinCos>(k, padded, a0, w0, p0, v0, f0, a1, w1, p1, v1);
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

// The fused closed-loop interval (cart_pole_step_linear): the constants of one step.
struct LoopConsts {
  Consts k;
  double lo, hi;          // the applied force's bounds (infinite when not clipped)
  double fa, fp, ta, tp;  // the judge's failure and target bounds on |angle| and |position|
  double penalty;         // the failure's reward at this step, -2 (N - t)
  double scale[4];        // the plant noise's standard deviation per component
};

// One lane of the fused interval, in the arithmetic of the separate passes it replaces: the
// policy (policy_fixed<4> in rollout/rollout.cpp, then the offset, then the exploration), the clipping
// (clamp_lanes), one RK4 step (rk4_lane), the noise, the judge and the reward (judge_loop and
// reward_loop in cart_pole.cpp) and the return. Returns whether every stage angle was inside the
// range of SC.
template <class SC, bool Offset, bool Explore, bool Noise>
[[gnu::always_inline]] inline bool closed_loop_lane(const LoopConsts& c, double& th, double& dth, double& x, double& dx,
                                                    double g0, double g1, double g2, double g3, double off, double sig,
                                                    double e, double n0, double n1, double n2, double n3, double& u,
                                                    double& f, double& r, double& ret, std::uint64_t& failed) {
  double acc = g0 * th;
  acc = acc + g1 * dth;
  acc = acc + g2 * x;
  acc = acc + g3 * dx;
  if constexpr (Offset) acc = acc + off;
  if constexpr (Explore) acc = sig > 0.0 ? acc + sig * e : acc;
  u = acc;
  f = acc < c.lo ? c.lo : (c.hi < acc ? c.hi : acc);
  const bool in_range = rk4_lane<SC>(c.k, th, dth, x, dx, f);
  if constexpr (Noise) {
    th = th + c.scale[0] * n0;
    dth = dth + c.scale[1] * n1;
    x = x + c.scale[2] * n2;
    dx = dx + c.scale[3] * n3;
  } else {
    (void)n0, (void)n1, (void)n2, (void)n3;
  }
  const double a = std::abs(th), q = std::abs(x);
  // a non-finite state fails, as in judge_loop
  const std::uint64_t alive = static_cast<std::uint64_t>(a <= c.fa) & static_cast<std::uint64_t>(q <= c.fp);
  const std::uint64_t target = static_cast<std::uint64_t>(a <= c.ta) & static_cast<std::uint64_t>(q <= c.tp);
  // two selects (a nested conditional keeps GCC from if-converting the loop)
  const double other = target != 0 ? 0.0 : -1.0;
  r = alive != 0 ? other : c.penalty;
  ret = ret + r;
  failed = 1 - alive;
  return in_range;
}

// The arrays of one fused interval: inputs at stride `s`, outputs one pointer each.
struct LoopArrays {
  std::size_t s;
  const double *x, *ret, *g, *off, *sig, *eps, *xi;  // xi: 4 x s plant-noise normals
  double *th, *dth, *pos, *vel, *ret_next, *u, *f, *r;
  std::uint64_t* ended;
};

// One vector pass of closed_loop_lane<SC, ...> over lanes [0, padded); counts the lanes [0, n)
// that ended into `fails` and returns nonzero if some lane left the range of SC.
template <class SC, bool Offset, bool Explore, bool Noise>
[[gnu::always_inline]] inline std::uint64_t closed_loop_pass(
    const LoopConsts& consts, std::size_t padded, std::size_t n, std::size_t s, const double* __restrict x,
    const double* __restrict ret, const double* __restrict g, const double* __restrict off,
    const double* __restrict sig, const double* __restrict eps, const double* __restrict xi, double* __restrict o_th,
    double* __restrict o_dth, double* __restrict o_pos, double* __restrict o_vel, double* __restrict o_ret,
    double* __restrict o_u, double* __restrict o_f, double* __restrict o_r, std::uint64_t* __restrict o_ended,
    std::size_t& fails) {
  const LoopConsts c = consts;  // a copy, which the stores below cannot alias
  std::uint64_t out_of_range = 0, failures = 0;
  for (std::size_t i = 0; i < padded; ++i) {
    double th = x[i], dth = x[s + i], p = x[2 * s + i], v = x[3 * s + i], rt = ret[i];
    double u = 0.0, f = 0.0, r = 0.0;
    std::uint64_t failed = 0;
    const bool in = closed_loop_lane<SC, Offset, Explore, Noise>(
        c, th, dth, p, v, g[i], g[s + i], g[2 * s + i], g[3 * s + i], Offset ? off[i] : 0.0, Explore ? sig[i] : 0.0,
        Explore ? eps[i] : 0.0, Noise ? xi[i] : 0.0, Noise ? xi[s + i] : 0.0, Noise ? xi[2 * s + i] : 0.0,
        Noise ? xi[3 * s + i] : 0.0, u, f, r, rt, failed);
    out_of_range |= static_cast<std::uint64_t>(!in);
    failures += failed & static_cast<std::uint64_t>(i < n);
    o_th[i] = th;
    o_dth[i] = dth;
    o_pos[i] = p;
    o_vel[i] = v;
    o_ret[i] = rt;
    o_u[i] = u;
    o_f[i] = f;
    o_r[i] = r;
    o_ended[i] = failed;
  }
  fails = static_cast<std::size_t>(failures);
  return out_of_range;
}

template <class SC, bool Offset, bool Explore, bool Noise>
[[gnu::always_inline]] inline std::uint64_t closed_loop_pass(const LoopConsts& c, std::size_t padded, std::size_t n,
                                                             const LoopArrays& a, std::size_t& fails) {
  return closed_loop_pass<SC, Offset, Explore, Noise>(c, padded, n, a.s, a.x, a.ret, a.g, a.off, a.sig, a.eps, a.xi,
                                                      a.th, a.dth, a.pos, a.vel, a.ret_next, a.u, a.f, a.r, a.ended,
                                                      fails);
}

// The three tiers of sin/cos (see SmallSinCos) for one fused interval; returns the lanes that ended.
template <bool Offset, bool Explore, bool Noise>
[[gnu::always_inline]] inline std::size_t closed_loop_tiers(const LoopConsts& c, std::size_t n, const LoopArrays& a) {
  const std::size_t padded = (n + kPad - 1) / kPad * kPad;
  std::size_t fails = 0;
  if (closed_loop_pass<SmallSinCos, Offset, Explore, Noise>(c, padded, n, a, fails) == 0) return fails;
  if (closed_loop_pass<PolySinCos, Offset, Explore, Noise>(c, padded, n, a, fails) == 0) return fails;
  // some stage angle past kSinCosMax (or not finite): those lanes again in scalar
  const std::size_t s = a.s;
  fails = 0;
  for (std::size_t i = 0; i < n; ++i) {
    auto lane = [&](auto sc) {
      using SC = decltype(sc);
      double th = a.x[i], dth = a.x[s + i], p = a.x[2 * s + i], v = a.x[3 * s + i], rt = a.ret[i];
      double u = 0.0, f = 0.0, r = 0.0;
      std::uint64_t failed = 0;
      const bool in = closed_loop_lane<SC, Offset, Explore, Noise>(
          c, th, dth, p, v, a.g[i], a.g[s + i], a.g[2 * s + i], a.g[3 * s + i], Offset ? a.off[i] : 0.0,
          Explore ? a.sig[i] : 0.0, Explore ? a.eps[i] : 0.0, Noise ? a.xi[i] : 0.0, Noise ? a.xi[s + i] : 0.0,
          Noise ? a.xi[2 * s + i] : 0.0, Noise ? a.xi[3 * s + i] : 0.0, u, f, r, rt, failed);
      if (in) {
        a.th[i] = th;
        a.dth[i] = dth;
        a.pos[i] = p;
        a.vel[i] = v;
        a.ret_next[i] = rt;
        a.u[i] = u;
        a.f[i] = f;
        a.r[i] = r;
        a.ended[i] = failed;
      }
      return in;
    };
    if (!lane(PolySinCos{})) lane(AnySinCos{});
    fails += a.ended[i];
  }
  return fails;
}

PGBENCH_SIMD_CLONES std::size_t closed_loop_block(const LoopConsts& c, std::size_t n, bool offset, bool explore,
                                                  bool noise, const LoopArrays& a) {
  switch ((offset ? 4 : 0) + (explore ? 2 : 0) + (noise ? 1 : 0)) {
    case 0:
      return closed_loop_tiers<false, false, false>(c, n, a);
    case 1:
      return closed_loop_tiers<false, false, true>(c, n, a);
    case 2:
      return closed_loop_tiers<false, true, false>(c, n, a);
    case 3:
      return closed_loop_tiers<false, true, true>(c, n, a);
    case 4:
      return closed_loop_tiers<true, false, false>(c, n, a);
    case 5:
      return closed_loop_tiers<true, false, true>(c, n, a);
    case 6:
      return closed_loop_tiers<true, true, false>(c, n, a);
    default:
      return closed_loop_tiers<true, true, true>(c, n, a);
  }
}

Consts kernel_consts(const CartPoleConfig& p) {
  Consts k{};
  const double m = p.mass_cart + p.mass_pole;
  k.gm = p.gravity * m;
  k.inv_m = 1.0 / m;
  k.ml = p.mass_pole * p.half_length;
  k.ml_m = k.ml / m;
  k.l43m = 4.0 / 3.0 * p.half_length * m;
  k.h = p.dt / p.rk4_substeps;
  k.h2 = 0.5 * k.h;
  k.h6 = k.h / 6.0;
  k.h2h2 = k.h2 * k.h2;
  k.hh2 = k.h * k.h2;
  return k;
}

}  // namespace

void cart_pole_step_lanes(const CartPoleConfig& p, std::size_t n, double* angle, double* omega, double* pos,
                          double* vel, const double* force) {
  const Consts k = kernel_consts(p);
  for (int sub = 0; sub < p.rk4_substeps; ++sub)
    for (std::size_t j = 0; j < n; j += kChunk)
      rk4_chunk(k, std::min(kChunk, n - j), angle + j, omega + j, pos + j, vel + j, force + j);
}

std::size_t cart_pole_step_linear(const CartPoleConfig& p, const LinearBlock& b, int t, int steps) {
  LoopConsts c{};
  c.k = kernel_consts(p);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  c.lo = p.clip_force ? -p.force_limit : -kInf;
  c.hi = p.clip_force ? p.force_limit : kInf;
  c.fa = p.fail_angle;
  c.fp = p.fail_position;
  c.ta = p.target_angle;
  c.tp = p.target_position;
  c.penalty = step_reward(Region::kFailed, t, steps);
  const std::size_t s = b.stride;
  const bool noise = p.noise_level > 0.0 && b.noise != nullptr;
  thread_local std::vector<double> xi;
  if (noise) {
    // each lane's engine draws the angle's, the angular velocity's, the position's and the
    // velocity's normal, in that order (as CartPole::step_lanes)
    xi.resize(4 * s);
    normal_lanes(*b.noise, b.n, 4, s, xi.data());
    for (std::size_t k = 0; k < 4; ++k) c.scale[k] = p.noise_level * p.noise_std_factors[k];
  }
  const LoopArrays a{s,
                     b.x,
                     b.ret,
                     b.gains,
                     b.offset,
                     b.sigma,
                     b.eps,
                     noise ? xi.data() : nullptr,
                     b.x_next,
                     b.x_next + s,
                     b.x_next + 2 * s,
                     b.x_next + 3 * s,
                     b.ret_next,
                     b.action,
                     b.applied,
                     b.reward,
                     b.ended};
  return closed_loop_block(c, b.n, b.offset != nullptr, b.sigma != nullptr, noise, a);
}

}  // namespace pgbench
