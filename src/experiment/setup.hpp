#pragma once
// Start states, test sets, initial controllers and the stability test used to draw them.
#include <vector>

#include "config/config.hpp"
#include "core/rng.hpp"
#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

// angle ~ U[-angle, angle], then position ~ U[-position, position]; velocities 0.
State draw_start(const StartConfig& c, Rng& rng);
std::vector<State> draw_starts(const StartConfig& c, int count, Rng& rng);

// Discrete-time linearisation x' = A x + B F of one control interval around the upright rest
// state (central differences of the RK4 map) and the spectral radius of A + B theta^T.
double closed_loop_spectral_radius(const PlantConfig& p, const Vec4& gains);
// True when the linearised closed loop under u = theta^T x is asymptotically stable.
bool is_stabilising(const PlantConfig& p, const Vec4& gains);

// The initial controller of a repeat, per InitConfig::kind. random_stabilising redraws from its
// box until is_stabilising (at most 10,000 draws; then it returns the last draw, which the
// caller's tests flag as unstable: the box is then misconfigured).
Vec4 draw_initial_gains(const Config& cfg, Rng& rng);

}  // namespace pgbench
