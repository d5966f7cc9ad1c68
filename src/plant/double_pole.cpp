#include "plant/double_pole.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace pgbench {
namespace {
DoublePoleParams double_pole_params(const DoublePoleConfig& c) {
  DoublePoleParams p;
  p.l1 = c.half_length1;
  p.l2 = c.half_length2;
  p.m1 = c.mass_pole1;
  p.m2 = c.mass_pole2;
  p.mc = c.mass_cart;
  p.mu_p = c.hinge_friction;
  p.mu_c = c.cart_friction;
  p.g = c.gravity;
  p.force_limit = c.force_limit;
  return p;
}
}  // namespace

DoublePole::DoublePole(const DoublePoleConfig& c) : c_(c), p_(double_pole_params(c)), smooth_(p_) {
  smooth_.mu_c = 0.0;
  spec_.state_names = {"position", "velocity", "angle1", "angular_velocity1", "angle2", "angular_velocity2"};
  spec_.state_units = {"m", "m/s", "rad", "rad/s", "rad", "rad/s"};
  spec_.action_names = {"force"};
  spec_.action_units = {"N"};
}

void DoublePole::draw_start(Rng& rng, double* x) const {
  std::fill(x, x + 6, 0.0);
  x[2] = rng.uniform(-c_.start.angle1, c_.start.angle1);
  x[0] = rng.uniform(-c_.start.position, c_.start.position);
}

void DoublePole::integrate(const DoublePoleParams& p, const double* x, double f, double* next) const {
  const double h = c_.dt / static_cast<double>(c_.rk4_substeps);
  double a[6], b[6];
  std::copy(x, x + 6, a);
  for (int k = 0; k < c_.rk4_substeps; ++k) {
    double_pole_rk4(p, a, f, h, b);
    std::copy(b, b + 6, a);
  }
  std::copy(a, a + 6, next);
}

std::vector<Level> DoublePole::levels(int) const { return {absolute_level(-120.0), absolute_level(-80.0)}; }

void DoublePole::interval(const double* x, const double* f, double* next) const { integrate(p_, x, f[0], next); }
void DoublePole::smooth_interval(const double* x, const double* f, double* next) const {
  integrate(smooth_, x, f[0], next);
}

Region DoublePole::judge(const double* x) const {
  const bool finite = std::isfinite(x[0]) && std::isfinite(x[2]) && std::isfinite(x[4]);
  if (!finite || std::abs(x[0]) > c_.fail_position || std::abs(x[2]) > c_.fail_angle || std::abs(x[4]) > c_.fail_angle)
    return Region::kFailed;
  if (std::abs(x[0]) <= c_.target_position && std::abs(x[2]) <= c_.target_angle && std::abs(x[4]) <= c_.target_angle)
    return Region::kTarget;
  return Region::kOther;
}

std::size_t DoublePole::step_lanes(BatchState& s, std::size_t n, const double* u, RngLanes* noise, int t, int steps,
                                   const StepOutput& out) const {
  // the plant noise: each lane's engine draws its components' normals in component order
  thread_local std::vector<double> xi;
  if (noisy()) {
    xi.resize(6 * n);
    normal_lanes(*noise, n, 6, n, xi.data());
  }
  std::size_t ends = 0;
  double x[6], next[6];
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < 6; ++k) x[k] = s.comp(k)[i];
    const double f = c_.clip_force ? std::clamp(u[i], -c_.force_limit, c_.force_limit) : u[i];
    out.applied[i] = f;
    integrate(p_, x, f, next);
    if (noisy())
      for (std::size_t k = 0; k < 6; ++k) next[k] += c_.noise_level * c_.noise_std_factors[k] * xi[k * n + i];
    for (std::size_t k = 0; k < 6; ++k) s.comp(k)[i] = next[k];
    const Region r = judge(next);
    out.reward[i] = step_reward(r, t, steps);
    out.ended[i] = r == Region::kFailed ? 1 : 0;
    ends += r == Region::kFailed ? 1 : 0;
  }
  return ends;
}

InitConfig double_pole_init() {
  InitConfig i;
  i.kind = "random_stabilising";
  i.gains = {-0.684354, -1.71657, -45.0264, -11.9465, 38.1598, 3.20759};
  for (const double k : i.gains) {
    i.stab_low.push_back(k < 0 ? 1.5 * k : 0.5 * k);
    i.stab_high.push_back(k < 0 ? 0.5 * k : 1.5 * k);
  }
  i.low = i.stab_low;
  i.high = i.stab_high;
  return i;
}

void validate_double_pole(const DoublePoleConfig& c) {
  if (c.noise_std_factors.size() != 6)
    throw ConfigError("/plant/noise_std_factors: expected 6 numbers, one per state component");
  if (c.target_angle >= c.fail_angle) throw ConfigError("/plant/target_angle: must be below /plant/fail_angle");
  if (c.target_position >= c.fail_position)
    throw ConfigError("/plant/target_position: must be below /plant/fail_position");
}

}  // namespace pgbench
