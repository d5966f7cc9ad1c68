#include "plant/cart_pole.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/simd.hpp"

namespace pgbench {

CartPoleState cart_pole_derivative(const CartPoleConfig& p, const CartPoleState& x, double f) {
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
inline CartPoleState axpy(const CartPoleState& x, double h, const CartPoleState& k) {
  return {x[0] + h * k[0], x[1] + h * k[1], x[2] + h * k[2], x[3] + h * k[3]};
}
}  // namespace

CartPoleState cart_pole_rk4(const CartPoleConfig& p, const CartPoleState& x, double f, double h) {
  const CartPoleState k1 = cart_pole_derivative(p, x, f);
  const CartPoleState k2 = cart_pole_derivative(p, axpy(x, 0.5 * h, k1), f);
  const CartPoleState k3 = cart_pole_derivative(p, axpy(x, 0.5 * h, k2), f);
  const CartPoleState k4 = cart_pole_derivative(p, axpy(x, h, k3), f);
  CartPoleState y;
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return y;
}

CartPoleState cart_pole_interval(const CartPoleConfig& p, const CartPoleState& x, double f) {
  const double h = p.dt / p.rk4_substeps;
  CartPoleState y = x;
  for (int k = 0; k < p.rk4_substeps; ++k) y = cart_pole_rk4(p, y, f, h);
  return y;
}

double cart_pole_energy(const CartPoleConfig& p, const CartPoleState& x) {
  const double th = x[0], dth = x[1], dx = x[3];
  const double l = p.half_length;
  // pole centre of mass at (x + l sin th, l cos th); pole inertia about its centre m l^2 / 3
  const double vx = dx + l * dth * std::cos(th), vy = -l * dth * std::sin(th);
  const double kinetic = 0.5 * p.mass_cart * dx * dx + 0.5 * p.mass_pole * (vx * vx + vy * vy) +
                         0.5 * (p.mass_pole * l * l / 3.0) * dth * dth;
  return kinetic + p.mass_pole * p.gravity * l * std::cos(th);
}

void validate_cart_pole(const CartPoleConfig& p) {
  if (p.target_angle >= p.fail_angle) throw ConfigError("/plant/target_angle: must be below /plant/fail_angle");
  if (p.target_position >= p.fail_position)
    throw ConfigError("/plant/target_position: must be below /plant/fail_position");
}

CartPole::CartPole(const CartPoleConfig& p)
    : p_(p),
      spec_{{"angle", "angular_velocity", "position", "velocity"}, {"rad", "rad/s", "m", "m/s"}, {"force"}, {"N"}},
      scalar_(p.kernel == "scalar") {}

void CartPole::draw_start(Rng& rng, double* x) const {
  const double angle = rng.uniform(-p_.start.angle, p_.start.angle);
  const double position = rng.uniform(-p_.start.position, p_.start.position);
  x[0] = angle;
  x[1] = 0.0;
  x[2] = position;
  x[3] = 0.0;
}

std::vector<Level> cart_pole_levels() { return {absolute_level(-120.0), absolute_level(-80.0)}; }

InitConfig cart_pole_init() {
  InitConfig i;
  i.kind = "random_stabilising";
  i.low = {-50.0, -50.0, -50.0, -50.0};
  i.high = {50.0, 50.0, 50.0, 50.0};
  i.gains = {30.61, 7.77, 0.45, 1.72};
  i.stab_low = {5.0, 0.5, 0.5, 0.5};
  i.stab_high = {45.0, 10.0, 4.0, 8.0};
  return i;
}

void CartPole::interval(const double* x, const double* f, double* next) const {
  const CartPoleState y = cart_pole_interval(p_, CartPoleState{x[0], x[1], x[2], x[3]}, f[0]);
  std::copy(y.begin(), y.end(), next);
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

// r_i = step_reward(region_i, t, N) with `penalty` the failure's -2 (N - t), ended_i = failed;
// returns the number of failed lanes
PGBENCH_SIMD_CLONES std::size_t reward_loop(std::size_t n, const Region* __restrict region, double penalty,
                                            double* __restrict reward, std::uint64_t* __restrict ended) {
  std::size_t failures = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Region r = region[i];
    reward[i] = r == Region::kFailed ? penalty : (r == Region::kTarget ? 0.0 : -1.0);
    ended[i] = r == Region::kFailed ? 1U : 0U;
    failures += r == Region::kFailed ? 1U : 0U;
  }
  return failures;
}
}  // namespace

std::size_t CartPole::step_lanes(BatchState& s, std::size_t n, const double* u, RngLanes* noise, int t, int steps,
                                 const StepOutput& out) const {
  // the applied force: clipped, or the commanded one
  double* const force = out.applied;
  if (p_.clip_force)
    clamp_lanes(u, force, n, -p_.force_limit, p_.force_limit);
  else
    std::copy(u, u + n, force);
  double *const angle = s.comp(0), *const omega = s.comp(1), *const pos = s.comp(2), *const vel = s.comp(3);
  // one control interval
  if (scalar_) {
    for (std::size_t i = 0; i < n; ++i) {
      const CartPoleState y = cart_pole_interval(p_, CartPoleState{angle[i], omega[i], pos[i], vel[i]}, force[i]);
      angle[i] = y[0];
      omega[i] = y[1];
      pos[i] = y[2];
      vel[i] = y[3];
    }
  } else {
    cart_pole_step_lanes(p_, n, angle, omega, pos, vel, force);
  }
  if (noisy()) {
    // noisy plant: x(t+1) = f(x(t), u(t)) + xi, xi_k ~ N(0, (noise_level * s_k)^2); each lane's
    // engine draws the angle's, the angular velocity's, the position's and the velocity's
    // normal, in that order
    const auto& f = p_.noise_std_factors;
    thread_local std::vector<double> xi;
    xi.resize(4 * n);
    normal_lanes(*noise, n, 4, n, xi.data());
    for (std::size_t k = 0; k < 4; ++k) {
      double* v = s.comp(k);
      const double* d = xi.data() + k * n;
      const double scale = p_.noise_level * f[k];
      for (std::size_t i = 0; i < n; ++i) v[i] += scale * d[i];
    }
  }
  // the reward, judged on the state after the step (two vectorised loops: the judge's flags to
  // regions, the regions to rewards)
  thread_local std::vector<Region> region;
  region.resize(n);
  judge_loop(angle, pos, n, p_.fail_angle, p_.fail_position, p_.target_angle, p_.target_position, region.data());
  return reward_loop(n, region.data(), step_reward(Region::kFailed, t, steps), out.reward, out.ended);
}

void CartPole::judge_lanes(const BatchState& s, std::size_t n, Region* out) const {
  judge_loop(s.comp(0), s.comp(2), n, p_.fail_angle, p_.fail_position, p_.target_angle, p_.target_position, out);
}

double CartPole::applied_force(double u) const {
  return p_.clip_force ? std::clamp(u, -p_.force_limit, p_.force_limit) : u;
}

Region CartPole::judge(const CartPoleState& x) const {
  const double a = std::abs(x[0]), q = std::abs(x[2]);
  // written so that a non-finite state counts as failed
  if (!(a <= p_.fail_angle) || !(q <= p_.fail_position)) return Region::kFailed;
  if (a <= p_.target_angle && q <= p_.target_position) return Region::kTarget;
  return Region::kOther;
}

}  // namespace pgbench
