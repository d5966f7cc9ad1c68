#pragma once
// The discrete-time linear-quadratic regulator (plant.name = "lqr"): x_{t+1} = A x_t + B u_t +
// w_t, w_t ~ N(0, W), x_0 ~ N(mu0, S0), and the step reward -(x_t^T Q x_t + u_t^T R u_t) on
// the state before the step and the action applied in it. No failure and no target; a state
// beyond divergence_bound ends the episode with divergence_penalty. The exact expected cost of
// a static gain is plant/lqr_math.hpp's J(K).
#include <Eigen/Core>

#include "config/core_config.hpp"
#include "plant/lqr_config.hpp"
#include "plant/lqr_math.hpp"
#include "plant/plant.hpp"

namespace pgbench {

class Lqr final : public Plant {
 public:
  explicit Lqr(const LqrConfig& c);
  const PlantSpec& spec() const override { return spec_; }
  bool noisy() const override { return noisy_; }
  void draw_start(Rng& rng, double* x) const override;
  std::size_t step_lanes(BatchState& s, std::size_t n, const double* u, RngLanes* noise, int t, int steps,
                         const StepOutput& out) const override;
  void interval(const double* x, const double* f, double* next) const override;
  double worst_return(int steps) const override;
  // An LQR's cost is unbounded: a test cost more than kDivergedCostRatio times the initial
  // controller's (or a non-finite one) is a diverged run, an unstable closed loop.
  bool return_diverged(double test_return, double initial_return) const override;
  static constexpr double kDivergedCostRatio = 1e6;
  // Relative to the exact optimum J* of the test horizon (the best static gain): a mean test
  // cost within 10% of J* ("gap_0.1", the level -1.1 J*) and within 1% ("gap_0.01").
  std::vector<Level> levels(int test_steps) const override;
  // -J(K), exact (plant/lqr_math.hpp); the action limit is ignored (J assumes unbounded inputs)
  std::optional<double> exact_return(const double* gains, int steps) const override;
  const LqrConfig& config() const { return c_; }
  // The problem of plant/lqr_math.hpp over `steps` steps.
  LqrProblem problem(int steps) const;

 private:
  LqrConfig c_;
  PlantSpec spec_;
  Eigen::MatrixXd a_, b_, q_, r_, w_sqrt_, s0_sqrt_;
  Eigen::VectorXd mu0_;
  bool noisy_ = false;
};

// The settings' matrices as Eigen matrices (row-major flat vectors, shapes from states/inputs).
Eigen::MatrixXd lqr_matrix(const std::vector<double>& v, int rows, int cols);

// The LQR's initial controller: the zero gain, as in the ARS code; its size follows plant.states
// and plant.inputs, so no vector has a default (init.kind = uniform or fixed must set its own).
InitConfig lqr_init();

}  // namespace pgbench
