#pragma once
// The double pole on a cart (plant.name = "doublepole"): two poles hinged side by side on one
// cart, state (x, xdot, theta1, theta1dot, theta2, theta2dot), Wieland's equations
// (plant/double_pole_dynamics.hpp) integrated by RK4, and the paper's reward form: failure
// (|x| > 2.4 m, or either |theta_i| > 36 degrees) gives -2 (N - t) and ends the episode, the
// target (|x|, |theta_1|, |theta_2| <= 0.05) gives 0, any other step -1.
#include "config/core_config.hpp"
#include "plant/double_pole_config.hpp"
#include "plant/double_pole_dynamics.hpp"
#include "plant/plant.hpp"
#include "plant/pole_reward.hpp"

namespace pgbench {

class DoublePole final : public Plant {
 public:
  explicit DoublePole(const DoublePoleConfig& c);
  const PlantSpec& spec() const override { return spec_; }
  bool noisy() const override { return c_.noise_level > 0.0; }
  // theta1 ~ U[-angle1, angle1], then x ~ U[-position, position]; the rest 0
  void draw_start(Rng& rng, double* x) const override;
  std::size_t step_lanes(BatchState& s, std::size_t n, const double* u, RngLanes* noise, int t, int steps,
                         const StepOutput& out) const override;
  void interval(const double* x, const double* f, double* next) const override;
  // without the Coulomb cart friction, whose derivative at xdot = 0 is undefined
  void smooth_interval(const double* x, const double* f, double* next) const override;
  double worst_return(int steps) const override { return step_reward(Region::kFailed, 0, steps); }
  // The cart-pole's -120 and -80: the same reward (plant/pole_reward.hpp) on the same 500-step
  // tests, where the best linear controller scores near -58 (docs/plants/doublepole.md).
  std::vector<Level> levels(int test_steps) const override;
  Region judge(const double* x) const;

 private:
  DoublePoleConfig c_;
  DoublePoleParams p_, smooth_;  // smooth_: p_ without the cart friction
  void integrate(const DoublePoleParams& p, const double* x, double f, double* next) const;
  PlantSpec spec_;
};

void validate_double_pole(const DoublePoleConfig& c);
// The double pole's initial controllers: random_stabilising over the box of +-50% around K_ref,
// the DARE gain (Q = I, R = 1) of its linearisation without the Coulomb cart friction (whose
// derivative at rest is undefined); docs/methods.md gives its derivation and calibration. The
// uniform box is the same, and the fixed start K_ref itself.
InitConfig double_pole_init();

}  // namespace pgbench
