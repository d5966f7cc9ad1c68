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
// Total mechanical energy [J] (kinetic + potential of the pole's centre of mass, pivot height 0).
double cart_pole_energy(const PlantConfig& p, const State& x);

class CartPole final : public Plant {
 public:
  explicit CartPole(const PlantConfig& p) : p_(p) {}
  void step(BatchState& s, const double* force, const std::uint8_t* active, Rng* noise) const override;
  double applied_force(double u) const override;
  Region judge(const State& x) const override;
  bool noisy() const override { return p_.noise_level > 0.0; }
  const PlantConfig& config() const { return p_; }

 private:
  PlantConfig p_;
};

}  // namespace pgbench
