#pragma once
// Certified settled sets, for the early exit of settled episodes (docs/performance.md#early-exit).
// For a noise-free closed loop x' = f(x) with f(0) = 0, certify_settled finds an ellipsoid
// S = {x : |U x|^2 <= level} (U upper triangular) inside given bounds on some components (a
// plant's target region) that f maps into itself:
//
//   1. P solves the discrete Lyapunov equation A' P A - P = -Q for A = M / r, M the Jacobian of
//      f at 0, r = (1 + rho(M)) / 2 (none when M is not stable) and Q = diag(weights): then
//      |M|_P < r. U is the transpose of P's Cholesky factor, |x|_P = |U x|. The weights shape
//      the set and change nothing else.
//   2. For a radius c, B is the box around S (half widths c sqrt((P^-1)_ii)). The plant encloses
//      the Jacobian of f over B in intervals [J] = J_m +- R. For x in S the mean value theorem
//      gives f(x) = J x for some J in [J] (B is convex and holds the segment from 0 to x), so
//      |f(x)|_P <= kappa |x|_P with kappa = sigma_max(U J_m U^-1) + |(|U| R |U^-1|)|_F.
//   3. kappa <= 1 - kSettleMargin proves f(S) inside S for the exact map f, up to the rounding
//      of kappa's own few matrix products (a slack of 1e-12, and the computed U^-1's residual);
//      the margin covers the floating-point map's rounding (some 1e-13 of |x|, times cond(U) in
//      |.|_P, which must stay below 1e6: docs/performance.md#early-exit). The search tries the
//      largest radius whose box meets the bounds, then, while kappa is too large, half the
//      radius where the line through kappa at rest and the last kappa would reach the bound (at
//      most half the last radius).
//
// The set is what the rollout engine tests each lane against: a state in S stays in S, so in
// the bounds, at every later step.
#include <cstddef>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "core/enclosure.hpp"

namespace pgbench {

struct SettledSet {
  std::size_t dim = 0;
  std::vector<double> u;  // dim x dim, row-major, upper triangular (0 below the diagonal)
  double level = 0.0;     // S = {x : |U x|^2 <= level}; a computed |U x|^2 <= level is inside it
  double kappa = 0.0;     // the proven contraction factor in |.|_P on S
  // Whether x (dim components) lies in S, computed as the engine's lane test computes it.
  bool contains(const double* x) const;
};

struct SettleProblem {
  std::size_t dim = 0;
  // Encloses the closed loop's Jacobian over the box |x_i| <= half[i] (dim x dim intervals,
  // row-major); false when the map is not smooth on the whole box (a force that would clip, an
  // angle past where its enclosures hold). half = 0 gives the Jacobian at rest.
  std::function<bool(const std::vector<double>& half, std::vector<Enclosure>& jacobian)> enclose;
  // |x_i| <= bound on all of S, as (i, bound) pairs: the plant's target region
  std::vector<std::pair<std::size_t, double>> bounds;
  // Q's diagonal (positive; missing entries 1): the plant's choice of the set's shape
  std::vector<double> weights;
};

// 1 - kappa at least this, for a certificate
inline constexpr double kSettleMargin = 1e-6;

// The certificate, or nullopt when the closed loop is not stable at 0 or none is proven.
std::optional<SettledSet> certify_settled(const SettleProblem& problem);

}  // namespace pgbench
