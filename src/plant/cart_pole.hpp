#pragma once
// The cart-pole of the paper's Appendix VI, integrated by classical fourth-order Runge-Kutta
// with the force held constant over each control interval.
#include "config/config.hpp"
#include "plant/plant.hpp"

namespace pgbench {

// Time derivative of the state under force f [N].
State cart_pole_derivative(const PlantConfig& p, const State& x, double f);
// One RK4 step of length h [s] under force f.
State cart_pole_rk4(const PlantConfig& p, const State& x, double f, double h);
// One control interval: p.rk4_substeps RK4 steps of length p.dt / p.rk4_substeps, no noise.
State cart_pole_interval(const PlantConfig& p, const State& x, double f);
// The batched kernel (cart_pole_batch.cpp): one control interval, no noise, for lanes [0, n)
// of the arrays, in place, under force[i]. It integrates the equations of cart_pole_interval,
// rearranged into fused multiply-adds, with sincos_poly (plant/sincos.hpp) for std::sin/cos,
// vectorised; trajectories agree with cart_pole_interval to the tolerance in docs/performance.md.
void cart_pole_step_lanes(const PlantConfig& p, std::size_t n, double* angle, double* omega, double* pos, double* vel,
                          const double* force);
// Total mechanical energy [J] (kinetic + potential of the pole's centre of mass, pivot height 0).
double cart_pole_energy(const PlantConfig& p, const State& x);

class CartPole final : public Plant {
 public:
  explicit CartPole(const PlantConfig& p) : p_(p), scalar_(p.kernel == "scalar") {}
  // plant.kernel selects the batched kernel (the default) or the scalar reference
  // cart_pole_interval, for every method below.
  void step(BatchState& s, const double* force, const std::uint8_t* active, Rng* noise) const override;
  double applied_force(double u) const override;
  Region judge(const State& x) const override;
  void step_lanes(BatchState& s, std::size_t n, const double* force, Rng* noise) const override;
  void applied_force_lanes(const double* u, double* f, std::size_t n) const override;
  void judge_lanes(const BatchState& s, std::size_t n, Region* out) const override;
  bool noisy() const override { return p_.noise_level > 0.0; }
  const PlantConfig& config() const { return p_; }

 private:
  void add_noise(BatchState& s, std::size_t i, Rng& noise) const;

  PlantConfig p_;
  bool scalar_;
};

}  // namespace pgbench
