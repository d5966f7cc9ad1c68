#include "experiment/setup.hpp"

#include <Eigen/Eigenvalues>
#include <complex>

#include "plant/cart_pole.hpp"

namespace pgbench {

State draw_start(const StartConfig& c, Rng& rng) {
  const double angle = rng.uniform(-c.angle, c.angle);
  const double position = rng.uniform(-c.position, c.position);
  return {angle, 0.0, position, 0.0};
}

std::vector<State> draw_starts(const StartConfig& c, int count, Rng& rng) {
  std::vector<State> v;
  v.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) v.push_back(draw_start(c, rng));
  return v;
}

double closed_loop_spectral_radius(const PlantConfig& p, const Vec4& gains) {
  // central differences of one control interval around x = 0, F = 0
  const double h = 1e-6;
  Eigen::Matrix4d a;
  Eigen::Vector4d b;
  for (std::size_t j = 0; j < 4; ++j) {
    State xp{}, xm{};
    xp[j] = h;
    xm[j] = -h;
    const State fp = cart_pole_interval(p, xp, 0.0), fm = cart_pole_interval(p, xm, 0.0);
    for (std::size_t i = 0; i < 4; ++i)
      a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (fp[i] - fm[i]) / (2.0 * h);
  }
  const State up = cart_pole_interval(p, State{}, h), um = cart_pole_interval(p, State{}, -h);
  for (std::size_t i = 0; i < 4; ++i) b(static_cast<Eigen::Index>(i)) = (up[i] - um[i]) / (2.0 * h);
  const Eigen::Matrix4d closed = a + b * gains.transpose();
  const Eigen::Vector4cd ev = closed.eigenvalues();
  double rho = 0.0;
  for (Eigen::Index i = 0; i < 4; ++i) rho = std::max(rho, std::abs(ev(i)));
  return rho;
}

bool is_stabilising(const PlantConfig& p, const Vec4& gains) { return closed_loop_spectral_radius(p, gains) < 1.0; }

Vec4 draw_initial_gains(const Config& cfg, Rng& rng) {
  const InitConfig& c = cfg.init;
  auto box = [&rng](const std::array<double, 4>& lo, const std::array<double, 4>& hi) {
    Vec4 g;
    for (std::size_t i = 0; i < 4; ++i) g(static_cast<Eigen::Index>(i)) = rng.uniform(lo[i], hi[i]);
    return g;
  };
  if (c.kind == "zero") return Vec4::Zero();
  if (c.kind == "fixed") return Vec4(c.gains[0], c.gains[1], c.gains[2], c.gains[3]);
  if (c.kind == "uniform") return box(c.low, c.high);
  Vec4 g = box(c.stab_low, c.stab_high);
  for (int tries = 1; tries < 10000 && !is_stabilising(cfg.plant, g); ++tries) g = box(c.stab_low, c.stab_high);
  return g;
}

}  // namespace pgbench
