#pragma once
// The cart-pole of the paper's Appendix VI, integrated by classical fourth-order Runge-Kutta
// with the force held constant over each control interval. State x = (angle [rad], angular
// velocity [rad/s], cart position [m], cart velocity [m/s]); one action, the force [N].
#include <array>

#include "config/core_config.hpp"
#include "plant/cart_pole_config.hpp"
#include "plant/plant.hpp"
#include "plant/pole_reward.hpp"

namespace pgbench {

// The cart-pole's own fixed-size state, for its scalar reference functions.
using CartPoleState = std::array<double, 4>;

// Time derivative of the state under force f [N].
CartPoleState cart_pole_derivative(const CartPoleConfig& p, const CartPoleState& x, double f);
// One RK4 step of length h [s] under force f.
CartPoleState cart_pole_rk4(const CartPoleConfig& p, const CartPoleState& x, double f, double h);
// One control interval: p.rk4_substeps RK4 steps of length p.dt / p.rk4_substeps, no noise.
CartPoleState cart_pole_interval(const CartPoleConfig& p, const CartPoleState& x, double f);
// The batched kernel (cart_pole_batch.cpp): one control interval, no noise, for lanes [0, n)
// of the arrays, in place, under force[i]. It integrates the equations of cart_pole_interval,
// rearranged into fused multiply-adds, with sincos_poly (plant/sincos.hpp) for std::sin/cos,
// vectorised; trajectories agree with cart_pole_interval to the tolerance in docs/performance.md.
void cart_pole_step_lanes(const CartPoleConfig& p, std::size_t n, double* angle, double* omega, double* pos,
                          double* vel, const double* force);
// The fused closed-loop interval of a block (Plant::step_linear) under p, for p.rk4_substeps == 1:
// the policy, the clipping, the batched kernel's RK4 step, the noise from b.noise, the judge and
// the reward in one vector pass over the lanes, bit for bit what the separate passes give.
std::size_t cart_pole_step_linear(const CartPoleConfig& p, const LinearBlock& b, int t, int steps);
// The certified settled set of the noise-free closed loop under F = K x (plant/settle.hpp) inside
// p's target region, for p's unclipped force (the box around the set must keep |K x| below
// p.force_limit when p.clip_force): cart_pole_settle.cpp encloses the Jacobian of
// cart_pole_interval's map in interval jets. nullopt when K does not stabilise or none is proven.
std::optional<SettledSet> cart_pole_settled_set(const CartPoleConfig& p, const double* gains);
// Total mechanical energy [J] (kinetic + potential of the pole's centre of mass, pivot height 0).
double cart_pole_energy(const CartPoleConfig& p, const CartPoleState& x);

// The paper's levels: the episodes to a mean test cost of -120 and of -80 (its Tables 1 to 3).
std::vector<Level> cart_pole_levels();
// The cart-pole's initial controllers: random_stabilising over a box calibrated so that the mean
// initial test cost is near -245.7 (docs/methods.md), the paper's uniform box of +-50, and the
// stabilising gains of a fixed start.
InitConfig cart_pole_init();

class CartPole final : public Plant {
 public:
  // p.kernel selects the batched kernel (the default) or the scalar reference
  // cart_pole_interval in step_lanes; start states follow p.start.
  explicit CartPole(const CartPoleConfig& p);
  const PlantSpec& spec() const override { return spec_; }
  bool noisy() const override { return p_.noise_level > 0.0; }
  // angle ~ U[-angle, angle], then position ~ U[-position, position]; velocities 0
  void draw_start(Rng& rng, double* x) const override;
  std::size_t step_lanes(BatchState& s, std::size_t n, const double* u, RngLanes* noise, int t, int steps,
                         const StepOutput& out) const override;
  // the fused pass (cart_pole_step_linear): the batched kernel with one RK4 step per interval
  bool steps_linear() const override { return !scalar_ && p_.rk4_substeps == 1; }
  std::size_t step_linear(const LinearBlock& b, int t, int steps) const override {
    return cart_pole_step_linear(p_, b, t, steps);
  }
  void interval(const double* x, const double* f, double* next) const override;
  // the early exit, for the batched kernel only (the scalar reference steps every episode to
  // its end) and unless plant.early_exit is false
  bool settles() const override { return p_.early_exit && !scalar_; }
  // cart_pole_settled_set, when settles()
  std::optional<SettledSet> settled_set(const double* gains) const override;
  double worst_return(int steps) const override { return step_reward(Region::kFailed, 0, steps); }
  // cart_pole_levels(), whatever the test's length
  std::vector<Level> levels(int) const override { return cart_pole_levels(); }

  // The pieces of step_lanes, for tests: the force the plant receives for a commanded u
  // (clipping), a state's region, and the vectorised judge over lanes [0, n).
  double applied_force(double u) const;
  Region judge(const CartPoleState& x) const;
  void judge_lanes(const BatchState& s, std::size_t n, Region* out) const;
  const CartPoleConfig& config() const { return p_; }

 private:
  CartPoleConfig p_;
  PlantSpec spec_;
  bool scalar_;
};

}  // namespace pgbench
