// The cart-pole's certified settled sets: cart_pole_interval's map, closed by F = K x, in interval
// jets (core/enclosure.hpp), so that certify_settled (plant/settle.cpp) gets an enclosure of its
// Jacobian over a whole box. The formulas are cart_pole_derivative's and cart_pole_rk4's, term
// for term, with their double constants taken as exact.
#include <array>
#include <cmath>

#include "plant/cart_pole.hpp"

namespace pgbench {

namespace {

using J4 = Jet<4>;
using JState = std::array<J4, 4>;

JState derivative(const CartPoleConfig& p, const JState& x, const J4& f) {
  const J4 &th = x[0], &dth = x[1], &dx = x[3];
  const J4 s = sin(th), c = cos(th);
  const double m = p.mass_cart + p.mass_pole, ml = p.mass_pole * p.half_length;
  const J4 q = sqr(dth);
  const J4 ddth = (p.gravity * s * J4(m) - (f + ml * q * s) * c) / (J4(4.0 / 3.0 * p.half_length * m) - ml * c * c);
  const J4 ddx = (f - ml * (ddth * c - q * s)) / J4(m);
  return {dth, ddth, dx, ddx};
}

JState axpy(const JState& x, double h, const JState& k) {
  return {x[0] + h * k[0], x[1] + h * k[1], x[2] + h * k[2], x[3] + h * k[3]};
}

JState rk4(const CartPoleConfig& p, const JState& x, const J4& f, double h) {
  const JState k1 = derivative(p, x, f);
  const JState k2 = derivative(p, axpy(x, 0.5 * h, k1), f);
  const JState k3 = derivative(p, axpy(x, 0.5 * h, k2), f);
  const JState k4 = derivative(p, axpy(x, h, k3), f);
  JState y;
  for (std::size_t i = 0; i < 4; ++i) y[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return y;
}

}  // namespace

std::optional<SettledSet> cart_pole_settled_set(const CartPoleConfig& p, const double* gains) {
  SettleProblem pr;
  pr.dim = 4;
  pr.bounds = {{0, p.target_angle}, {2, p.target_position}};
  // the velocities weighted 100: measured on five controllers, the episodes then enter the set
  // far earlier than with Q = I (docs/performance.md#early-exit)
  pr.weights = {1.0, 100.0, 1.0, 100.0};
  const std::array<double, 4> k{gains[0], gains[1], gains[2], gains[3]};
  pr.enclose = [&p, k](const std::vector<double>& half, std::vector<Enclosure>& jac) {
    JState x;
    for (std::size_t i = 0; i < 4; ++i) x[i] = J4::input(Enclosure(-half[i], half[i]), i);
    J4 f = k[0] * x[0];
    for (std::size_t i = 1; i < 4; ++i) f = f + k[i] * x[i];
    // the force must not clip anywhere on the box, with room for the rounding of the policy's sum
    const double limit = p.force_limit * (1.0 - 1e-9);
    if (p.clip_force && !(f.v.lo > -limit && f.v.hi < limit)) return false;
    const double h = p.dt / p.rk4_substeps;
    for (int sub = 0; sub < p.rk4_substeps; ++sub) x = rk4(p, x, f, h);
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = 0; j < 4; ++j) jac[i * 4 + j] = x[i].d[j];
    return true;
  };
  return certify_settled(pr);
}

std::optional<SettledSet> CartPole::settled_set(const double* gains) const {
  if (!settles()) return std::nullopt;
  return cart_pole_settled_set(p_, gains);
}

}  // namespace pgbench
