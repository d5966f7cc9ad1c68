#pragma once
// sin and cos of one argument together, as straight-line code that GCC vectorises in a loop
// over lanes. std::sin and std::cos of the same argument in one loop become a scalar `sincos`
// call, which keeps the batched plant kernel from vectorising; this is the way out.
//
// Method: Cody-Waite reduction x = q pi/2 + r with pi/2 split in three 33-bit parts (exact
// products for |q| < 2^20), then the minimax polynomials of fdlibm's __kernel_sin and
// __kernel_cos on |r| <= pi/4, evaluated by Estrin's scheme in explicit fused multiply-adds
// (std::fma: one rounding, the same bits on every CPU) for a short dependency chain, with
// cos r = 1 - r^2/2 + r^4 P(r^2) in two fmas. Error against the long-double value rounded to
// double, over 10^6 uniform arguments per range: at most 1 ulp for |x| <= 0.7 (73% of the
// results equal glibc's), 2 ulp for |x| <= 4 and up to kSinCosMax. fdlibm's extra-precise
// form of cos would keep 1 ulp on |x| <= 4 and costs the kernel about 6% (docs/performance.md).
// Outside |x| <= kSinCosMax (and for non-finite x) the result is meaningless: callers check
// the range and use std::sin/std::cos.
#include <bit>
#include <cmath>
#include <cstdint>

namespace pgbench {

inline constexpr double kSinCosMax = 0x1.0p19;  // |x| up to which sincos_poly is valid

// c0 + c1 z + ... + c5 z^5 by Estrin's scheme in fused multiply-adds (z2 = z^2): a shorter
// dependency chain than Horner's
[[gnu::always_inline]] inline double estrin5(double z, double z2, double c0, double c1, double c2, double c3, double c4,
                                             double c5) {
  return std::fma(z2, std::fma(z2, std::fma(z, c5, c4), std::fma(z, c3, c2)), std::fma(z, c1, c0));
}

// The polynomials of fdlibm's __kernel_sin and __kernel_cos on r, |r| <= pi/4 (see above)
[[gnu::always_inline]] inline void sincos_kernel(double r, double& ps, double& pc) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03, S3 = -1.98412698298579493134e-04,
                   S4 = 2.75573137070700676789e-06, S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03, C3 = 2.48015872894767294178e-05,
                   C4 = -2.75573143513906633035e-07, C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = r * r, z2 = z * z;
  ps = std::fma(z * r, estrin5(z, z2, S1, S2, S3, S4, S5, S6), r);                    // r + r^3 P(z)
  pc = std::fma(z2, estrin5(z, z2, C1, C2, C3, C4, C5, C6), std::fma(z, -0.5, 1.0));  // 1 - z/2 + z^2 Q(z)
}

inline constexpr double kSinCosSmall = 0.78;  // |x| up to which sincos_small equals sincos_poly

// sincos_poly without the argument reduction, for |x| <= kSinCosSmall (< pi/4): there the
// reduction is the identity (q = 0, r = x exactly, quadrant 0), so the result is bit for bit
// that of sincos_poly. The plant's angles stay within it (an episode fails at 0.7 rad), which
// saves the reduction in the hot loop; tests/test_batch_kernel.cpp checks the equality.
[[gnu::always_inline]] inline void sincos_small(double x, double& s, double& c) {
  double ps = 0.0, pc = 0.0;
  sincos_kernel(x, ps, pc);
  s = x == 0.0 ? x : ps;  // sin(-0) = -0
  c = pc;
}

[[gnu::always_inline]] inline void sincos_poly(double x, double& s, double& c) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kShift = 0x1.8p52;  // adding it rounds to an integer kept in the low mantissa bits
  constexpr double kPio2_1 = 1.57079632673412561417e+00, kPio2_2 = 6.07710050630396597660e-11,
                   kPio2_3 = 2.02226624871116645580e-21;
  const double shifted = x * kTwoOverPi + kShift;
  const double q = shifted - kShift;                                     // nearest integer to x 2/pi
  const std::uint64_t quadrant = std::bit_cast<std::uint64_t>(shifted);  // low bits: q mod 4
  double r = x - q * kPio2_1;
  r = r - q * kPio2_2;
  r = r - q * kPio2_3;
  double ps = 0.0, pc = 0.0;
  sincos_kernel(r, ps, pc);
  // sin(r + q pi/2) and cos(r + q pi/2) by quadrant: swap for odd q, then the signs
  const bool odd = (quadrant & 1) != 0;
  const double s0 = odd ? pc : ps, c0 = odd ? ps : pc;
  s = std::bit_cast<double>(std::bit_cast<std::uint64_t>(s0) ^ ((quadrant & 2) << 62));
  s = x == 0.0 ? x : s;  // sin(-0) = -0
  c = std::bit_cast<double>(std::bit_cast<std::uint64_t>(c0) ^ (((quadrant + 1) & 2) << 62));
}

}  // namespace pgbench
