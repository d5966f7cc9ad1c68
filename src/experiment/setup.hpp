#pragma once
// Initial controllers and the stability test used to draw them, for any plant.
#include <vector>

#include "core/rng.hpp"
#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"
#include "registry/run_config.hpp"

namespace pgbench {

// Discrete-time linearisation x' = A x + B u of one noise-free control interval around the
// origin (every plant's equilibrium), by central differences of Plant::interval.
struct Linearisation {
  Eigen::MatrixXd a;  // state_dim x state_dim
  Eigen::MatrixXd b;  // state_dim x action_dim
};
Linearisation linearise(const Plant& plant);

// The spectral radius of A + B K for the gains K (row-major, ParamLayout) of a linearisation.
double closed_loop_spectral_radius(const Linearisation& lin, const Vec& gains);
double closed_loop_spectral_radius(const Plant& plant, const Vec& gains);
// True when the linearised closed loop under u = K x is asymptotically stable.
bool is_stabilising(const Plant& plant, const Vec& gains);

// The initial gains of a repeat, per InitConfig::kind, one per gain of `layout`.
// random_stabilising redraws from its box until is_stabilising (at most 10,000 draws; then it
// returns the last draw, which the caller's tests flag as unstable: the box is then
// misconfigured).
Vec draw_initial_gains(const Config& cfg, const Plant& plant, const ParamLayout& layout, Rng& rng);

}  // namespace pgbench
