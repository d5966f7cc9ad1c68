#pragma once
// The cart-pole's settings: the section /plant when plant.name is "cartpole" (Appendix VI,
// Section III-A), with its start-state distribution.
#include <string>
#include <vector>

#include "config/visitor.hpp"

namespace pgbench {

struct StartConfig {
  double angle = 0.2;     // rad, start angle ~ U[-angle, angle]
  double position = 0.5;  // m, start position ~ U[-position, position]; velocities start at 0
};

struct CartPoleConfig {
  double mass_cart = 1.0;                                     // kg
  double mass_pole = 0.1;                                     // kg
  double half_length = 0.5;                                   // m, pivot to the pole's centre of mass
  double gravity = 9.81;                                      // m/s^2
  double dt = 0.02;                                           // s, control interval
  int rk4_substeps = 1;                                       // RK4 steps per control interval
  std::string kernel = "batched";                             // batched (vectorised) | scalar (reference)
  bool clip_force = true;                                     // false: the force is unbounded
  double force_limit = 10.0;                                  // N, |F| <= force_limit when clip_force
  double fail_angle = 0.7;                                    // rad, failure when |angle| > fail_angle
  double fail_position = 2.4;                                 // m, failure when |position| > fail_position
  double target_angle = 0.05;                                 // rad, target when |angle| <= target_angle ...
  double target_position = 0.05;                              // m, ... and |position| <= target_position
  double noise_level = 0.0;                                   // dimensionless; 0 is the deterministic plant
  std::vector<double> noise_std_factors{0.5, 2.0, 2.0, 2.0};  // state units per noise_level, per component
  StartConfig start;                                          // start-state distribution, training and test
  bool early_exit = true;  // stop a settled noise-free episode early (an execution setting, not echoed:
                           // docs/performance.md#early-exit)
};

inline void describe(StartConfig& c, ConfigVisitor& v) {
  v.field("angle", c.angle, "rad", "start angle ~ U[-angle, angle] (training and test)", Range::non_negative());
  v.field("position", c.position, "m", "start position ~ U[-position, position]; both velocities start at 0",
          Range::non_negative());
}

inline void describe(CartPoleConfig& c, ConfigVisitor& v) {
  v.field("mass_cart", c.mass_cart, "kg", "mass of the cart (mc)", Range::positive());
  v.field("mass_pole", c.mass_pole, "kg", "mass of the pole (mp; the appendix's second 'mc' and its 'ms')",
          Range::positive());
  v.field("half_length", c.half_length, "m", "half length of the pole (l)", Range::positive());
  v.field("gravity", c.gravity, "m/s^2", "gravitational acceleration (g)", Range::non_negative());
  v.field("dt", c.dt, "s", "control interval; the force is held constant over it", Range::positive());
  v.field("rk4_substeps", c.rk4_substeps, "1", "fourth-order Runge-Kutta steps per control interval",
          Range::closed(1, 1000000));
  v.choice("kernel", c.kernel, {"batched", "scalar"},
           "plant integrator: `batched` steps episodes together in vectorised code with a polynomial sin/cos; "
           "`scalar` is the reference, one episode at a time with std::sin/std::cos (docs/performance.md)");
  v.flag("clip_force", c.clip_force,
         "clip the applied force to [-force_limit, force_limit]; false: unbounded (Figure 5)");
  v.field("force_limit", c.force_limit, "N", "force bound when clip_force is true", Range::positive());
  v.field("fail_angle", c.fail_angle, "rad", "failure when |angle| > fail_angle", Range::positive());
  v.field("fail_position", c.fail_position, "m", "failure when |position| > fail_position", Range::positive());
  v.field("target_angle", c.target_angle, "rad",
          "target when |angle| <= target_angle and |position| <= target_position", Range::positive());
  v.field("target_position", c.target_position, "m", "see target_angle", Range::positive());
  v.field("noise_level", c.noise_level, "1",
          "noisy plant: after each step add N(0, (noise_level*s_i)^2) to state component i; 0 is deterministic",
          Range::non_negative());
  v.vec("noise_std_factors", c.noise_std_factors, "state units",
        "s_i: noise standard deviation per unit noise_level, per state component", Range::non_negative(), 4);
  section(v, "start", c.start, "start-state distribution (training and test)");
  v.execution_flag("early_exit", c.early_exit,
                   "stop simulating a noise-free episode of a linear controller once its state enters a set certified "
                   "never to leave the target region, its remaining steps counted as 0 (the same numbers; "
                   "docs/performance.md#early-exit); false steps every episode to its end");
}

// The cross-field checks of the cart-pole's settings (ConfigError naming the field).
void validate_cart_pole(const CartPoleConfig& c);

}  // namespace pgbench
