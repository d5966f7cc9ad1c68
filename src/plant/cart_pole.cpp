#include "plant/cart_pole.hpp"

#include <algorithm>
#include <cmath>

#include "core/simd.hpp"

namespace pgbench {

State cart_pole_derivative(const PlantConfig& p, const State& x, double f) {
  const double th = x[0], dth = x[1], dx = x[3];
  const double s = std::sin(th), c = std::cos(th);
  const double m = p.mass_cart + p.mass_pole, ml = p.mass_pole * p.half_length;
  // angular acceleration (Appendix VI, with the appendix's 'ms' read as the pole mass)
  const double ddth = (p.gravity * s * m - (f + ml * dth * dth * s) * c) / (4.0 / 3.0 * p.half_length * m - ml * c * c);
  // cart acceleration
  const double ddx = (f - ml * (ddth * c - dth * dth * s)) / m;
  return {dth, ddth, dx, ddx};
}

namespace {
inline State axpy(const State& x, double h, const State& k) {
  return {x[0] + h * k[0], x[1] + h * k[1], x[2] + h * k[2], x[3] + h * k[3]};
}
}  // namespace

State cart_pole_rk4(const PlantConfig& p, const State& x, double f, double h) {
  const State k1 = cart_pole_derivative(p, x, f);
  const State k2 = cart_pole_derivative(p, axpy(x, 0.5 * h, k1), f);
  const State k3 = cart_pole_derivative(p, axpy(x, 0.5 * h, k2), f);
  const State k4 = cart_pole_derivative(p, axpy(x, h, k3), f);
  State y;
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return y;
}

State cart_pole_interval(const PlantConfig& p, const State& x, double f) {
  const double h = p.dt / p.rk4_substeps;
  State y = x;
  for (int k = 0; k < p.rk4_substeps; ++k) y = cart_pole_rk4(p, y, f, h);
  return y;
}

double cart_pole_energy(const PlantConfig& p, const State& x) {
  const double th = x[0], dth = x[1], dx = x[3];
  const double l = p.half_length;
  // pole centre of mass at (x + l sin th, l cos th); pole inertia about its centre m l^2 / 3
  const double vx = dx + l * dth * std::cos(th), vy = -l * dth * std::sin(th);
  const double kinetic = 0.5 * p.mass_cart * dx * dx + 0.5 * p.mass_pole * (vx * vx + vy * vy) +
                         0.5 * (p.mass_pole * l * l / 3.0) * dth * dth;
  return kinetic + p.mass_pole * p.gravity * l * std::cos(th);
}

void CartPole::add_noise(BatchState& s, std::size_t i, Rng& noise) const {
  // noisy plant: x(t+1) = f(x(t), u(t)) + xi, xi_k ~ N(0, (noise_level * s_k)^2)
  const auto& f = p_.noise_std_factors;
  s.angle[i] += p_.noise_level * f[0] * noise.normal();
  s.omega[i] += p_.noise_level * f[1] * noise.normal();
  s.pos[i] += p_.noise_level * f[2] * noise.normal();
  s.vel[i] += p_.noise_level * f[3] * noise.normal();
}

void CartPole::step_lanes(BatchState& s, std::size_t n, const double* force, Rng* noise) const {
  if (scalar_) {
    for (std::size_t i = 0; i < n; ++i) s.set(i, cart_pole_interval(p_, s.get(i), force[i]));
  } else {
    cart_pole_step_lanes(p_, n, s.angle.data(), s.omega.data(), s.pos.data(), s.vel.data(), force);
  }
  if (noisy()) {
    // as add_noise for every lane: each lane's engine draws the angle's, the angular
    // velocity's, the position's and the velocity's normal, in that order
    const auto& f = p_.noise_std_factors;
    thread_local std::vector<double> xi;
    xi.resize(4 * n);
    double* const draws[] = {xi.data(), xi.data() + n, xi.data() + 2 * n, xi.data() + 3 * n};
    normal_lanes(noise, n, draws);
    std::vector<double>* comp[] = {&s.angle, &s.omega, &s.pos, &s.vel};
    for (std::size_t k = 0; k < 4; ++k) {
      double* v = comp[k]->data();
      const double* d = draws[k];
      const double scale = p_.noise_level * f[k];
      for (std::size_t i = 0; i < n; ++i) v[i] += scale * d[i];
    }
  }
}

void CartPole::step(BatchState& s, const double* force, const std::uint8_t* active, Rng* noise) const {
  // gathers the active episodes into a dense batch, steps it and scatters it back
  std::vector<std::size_t> lanes;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (active[i]) lanes.push_back(i);
  BatchState d(lanes.size());
  std::vector<double> f(lanes.size());
  std::vector<Rng> rngs;
  rngs.reserve(noisy() ? lanes.size() : 0);
  for (std::size_t j = 0; j < lanes.size(); ++j) {
    d.set(j, s.get(lanes[j]));
    f[j] = force[lanes[j]];
    if (noisy()) rngs.push_back(noise[lanes[j]]);
  }
  step_lanes(d, lanes.size(), f.data(), rngs.data());
  for (std::size_t j = 0; j < lanes.size(); ++j) {
    s.set(lanes[j], d.get(j));
    if (noisy()) noise[lanes[j]] = rngs[j];
  }
}

namespace {
// The per-lane loops of CartPole in free functions, cloned per instruction set like the kernel.
PGBENCH_SIMD_CLONES void clamp_lanes(const double* __restrict u, double* __restrict f, std::size_t n, double lo,
                                     double hi) {
  for (std::size_t i = 0; i < n; ++i) f[i] = u[i] < lo ? lo : (hi < u[i] ? hi : u[i]);  // std::clamp
}

PGBENCH_SIMD_CLONES void judge_loop(const double* __restrict angle, const double* __restrict pos, std::size_t n,
                                    double fa, double fp, double ta, double tp, Region* __restrict out) {
  for (std::size_t i = 0; i < n; ++i) {
    const double a = std::abs(angle[i]), q = std::abs(pos[i]);
    // as judge(), a non-finite state fails. Arithmetic on 64-bit flags instead of selects, so
    // that GCC vectorises the double compares with the byte store: kFailed 0, kTarget 1, kOther 2
    static_assert(static_cast<int>(Region::kFailed) == 0 && static_cast<int>(Region::kTarget) == 1 &&
                  static_cast<int>(Region::kOther) == 2);
    const std::uint64_t alive = static_cast<std::uint64_t>(a <= fa) & static_cast<std::uint64_t>(q <= fp);
    const std::uint64_t target = static_cast<std::uint64_t>(a <= ta) & static_cast<std::uint64_t>(q <= tp);
    out[i] = static_cast<Region>(static_cast<std::uint8_t>(alive * (2 - target)));
  }
}
}  // namespace

void CartPole::applied_force_lanes(const double* u, double* f, std::size_t n) const {
  if (p_.clip_force)
    clamp_lanes(u, f, n, -p_.force_limit, p_.force_limit);
  else
    std::copy(u, u + n, f);
}

void CartPole::judge_lanes(const BatchState& s, std::size_t n, Region* out) const {
  judge_loop(s.angle.data(), s.pos.data(), n, p_.fail_angle, p_.fail_position, p_.target_angle, p_.target_position,
             out);
}

double CartPole::applied_force(double u) const {
  return p_.clip_force ? std::clamp(u, -p_.force_limit, p_.force_limit) : u;
}

Region CartPole::judge(const State& x) const {
  const double a = std::abs(x[0]), q = std::abs(x[2]);
  // written so that a non-finite state counts as failed
  if (!(a <= p_.fail_angle) || !(q <= p_.fail_position)) return Region::kFailed;
  if (a <= p_.target_angle && q <= p_.target_position) return Region::kTarget;
  return Region::kOther;
}

}  // namespace pgbench
