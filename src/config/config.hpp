#pragma once
// Every setting of pgbench in one tree of plain structs. Defaults are the paper's values; each
// field's unit and meaning is stated once, in describe() below, which drives JSON loading,
// JSON echoing, validation and the generated preset reference (docs/presets.md).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pgbench {

struct PlantConfig {
  std::string name = "cartpole";                              // registry name of the plant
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
};

struct PolicyConfig {
  double sigma = 1.0;        // N, std of the Gaussian exploration (sigma^2 = 1 in the paper)
  bool learn_sigma = false;  // VPG/eNAC: also learn sigma as a fifth parameter
  double sigma_min = 0.05;   // N, floor for a learned sigma
};

struct StartConfig {
  double angle = 0.2;     // rad, start angle ~ U[-angle, angle]
  double position = 0.5;  // m, start position ~ U[-position, position]; velocities start at 0
};

struct FdConfig {
  std::string variant = "regression";   // regression | sequential
  double delta_max = 2.0;               // gain units, perturbations ~ U[-delta_max, delta_max]
  int perturbations_per_parameter = 2;  // K of the sequential variant
  bool common_random_numbers = true;    // all rollouts of one estimate share start and noise
};

struct VpgConfig {
  std::string baseline = "optimal";  // optimal (time-dependent, per component) | optimal_loo | none
};

struct EnacConfig {
  double ridge = 1e-10;  // relative Tikhonov term added to diag(X^T X) (scaled by its trace)
};

struct EstimatorConfig {
  std::string method = "vpg";          // registry name: fd | vpg | enac
  std::string scale = "episode_mean";  // episode_mean | sum | step_mean (gradient scaling)
  FdConfig fd;
  VpgConfig vpg;
  EnacConfig enac;
};

struct RpropConfig {
  double eta_minus = 0.5;
  double eta_plus = 1.2;
  double delta0 = 0.1;      // gain units
  double delta_min = 0.01;  // gain units
  double delta_max = 5.0;   // gain units
};

struct UpdaterConfig {
  std::string name = "rprop";  // registry name: gd | rprop | irprop- | irprop+
  std::optional<double> lr;    // gd step size; null: the paper's rate for the method
  RpropConfig rprop;
};

struct InitConfig {
  std::string kind = "random_stabilising";  // random_stabilising | zero | uniform | fixed
  // every vector has one entry per gain (action_dim x state_dim, row-major), checked against the plant
  std::vector<double> low{-50.0, -50.0, -50.0, -50.0};  // uniform: lower corner
  std::vector<double> high{50.0, 50.0, 50.0, 50.0};     // uniform: upper corner
  std::vector<double> gains{30.61, 7.77, 0.45, 1.72};   // fixed: the gains
  // random_stabilising: gains ~ U[stab_low, stab_high], redrawn until the linearised closed
  // loop is stable. The box is calibrated so that the mean initial test cost is near -245.7.
  std::vector<double> stab_low{5.0, 0.5, 0.5, 0.5};
  std::vector<double> stab_high{45.0, 10.0, 4.0, 8.0};
};

struct ProtocolConfig {
  int episodes = 50000;          // training episodes per repeat
  int episodes_per_update = 10;  // training episodes per gradient estimate and update
  int train_steps = 200;         // N of a training episode
  int eval_every = 50;           // training episodes between evaluations (and one at 0)
  int test_episodes = 50;        // episodes of one evaluation
  int test_steps = 500;          // N of a test episode
  int repeats = 20;              // independent learning runs
  std::uint64_t seed = 1;        // root seed of every random stream
  StartConfig start;             // start-state distribution, training and test
};

struct Config {
  PlantConfig plant;
  PolicyConfig policy;
  EstimatorConfig estimator;
  UpdaterConfig updater;
  InitConfig init;
  ProtocolConfig protocol;
};

// A field's value range; nullopt ends are open.
struct Range {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;
  static Range any() { return {}; }
  static Range positive() { return {0.0, std::nullopt, true, false}; }
  static Range non_negative() { return {0.0, std::nullopt, false, false}; }
  static Range at_least(double v) { return {v, std::nullopt, false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open_closed(double a, double b) { return {a, b, true, false}; }
};

// describe(): the one list of fields. A visitor V provides
//   v.field(key, ref, unit, doc, range)          for double, int, uint64, optional<double>
//   v.flag(key, ref, doc)                        for bool
//   v.choice(key, ref, {choices...}, doc)        for strings from a fixed set
//   v.component(key, ref, kind, doc)             for the name of a registered component (checked by the registry)
//   v.vec(key, ref, unit, doc, range, size)      for std::vector<double> (size 0: any length, checked later)
//   v.section(key, sub, doc)                     for a nested struct
template <class V>
void describe(PlantConfig& c, V& v) {
  v.component("name", c.name, "plant", "plant from the registry (`pgbench list`)");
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
}

template <class V>
void describe(PolicyConfig& c, V& v) {
  v.field("sigma", c.sigma, "N",
          "standard deviation of the Gaussian exploration of VPG and eNAC (the paper: variance 1)", Range::positive());
  v.flag("learn_sigma", c.learn_sigma,
         "VPG and eNAC also learn sigma as a fifth parameter (the open question of Section IV-B)");
  v.field("sigma_min", c.sigma_min, "N", "lower bound for a learned sigma", Range::positive());
}

template <class V>
void describe(StartConfig& c, V& v) {
  v.field("angle", c.angle, "rad", "start angle ~ U[-angle, angle] (training and test)", Range::non_negative());
  v.field("position", c.position, "m", "start position ~ U[-position, position]; both velocities start at 0",
          Range::non_negative());
}

template <class V>
void describe(FdConfig& c, V& v) {
  v.choice("variant", c.variant, {"regression", "sequential"},
           "regression: eq. (3) with all parameters perturbed at once; sequential: the paper's pseudocode, one "
           "parameter at a time");
  v.field("delta_max", c.delta_max, "gain units", "perturbations are drawn from U[-delta_max, delta_max]",
          Range::positive());
  v.field("perturbations_per_parameter", c.perturbations_per_parameter, "1",
          "K of the sequential variant: it uses 1 + 4K rollouts per estimate", Range::closed(1, 1000));
  v.flag("common_random_numbers", c.common_random_numbers,
         "all rollouts of one estimate share the start state and the plant-noise stream (the paper's fixed seed)");
}

template <class V>
void describe(VpgConfig& c, V& v) {
  v.choice("baseline", c.baseline, {"optimal", "optimal_loo", "none"},
           "optimal: the time-dependent per-component baseline b_i^t of the paper's algorithm, fitted on the same "
           "batch; optimal_loo: the same, each episode's from the other episodes only (unbiased); none: b = 0");
}

template <class V>
void describe(EnacConfig& c, V& v) {
  v.field("ridge", c.ridge, "1", "Tikhonov term added to the diagonal of X^T X, relative to its mean diagonal",
          Range::non_negative());
}

template <class V>
void describe(EstimatorConfig& c, V& v) {
  v.component("method", c.method, "estimator", "gradient estimator from the registry (`pgbench list`)");
  v.choice("scale", c.scale, {"episode_mean", "sum", "step_mean"},
           "scaling of VPG's gradient: mean over episodes of per-episode sums over steps (the paper's 1/s), plain sum "
           "over episodes, or additionally divided by the episode length N");
  v.section("fd", c.fd, "finite differences");
  v.section("vpg", c.vpg, "'vanilla' policy gradient");
  v.section("enac", c.enac, "episodic natural actor-critic");
}

template <class V>
void describe(RpropConfig& c, V& v) {
  v.field("eta_minus", c.eta_minus, "1", "step-size decrease factor on a sign change", Range::open_closed(0.0, 1.0));
  v.field("eta_plus", c.eta_plus, "1", "step-size increase factor when the sign is kept", Range::at_least(1.0));
  v.field("delta0", c.delta0, "gain units", "initial update value", Range::positive());
  v.field("delta_min", c.delta_min, "gain units", "lower bound of the update values", Range::non_negative());
  v.field("delta_max", c.delta_max, "gain units", "upper bound of the update values", Range::positive());
}

template <class V>
void describe(UpdaterConfig& c, V& v) {
  v.component("name", c.name, "updater", "update rule from the registry (`pgbench list`)");
  v.field("lr", c.lr, "gain units per gradient unit",
          "learning rate alpha of gd; null: the paper's rate for the method (fd 0.001, vpg 0.2, enac 0.01)",
          Range::positive());
  v.section("rprop", c.rprop, "Rprop parameters (Section II-D), shared by its variants");
}

template <class V>
void describe(InitConfig& c, V& v) {
  v.choice("kind", c.kind, {"random_stabilising", "zero", "uniform", "fixed"}, "initial controller of each repeat");
  v.vec("low", c.low, "gain units", "uniform: lower corner of the box", Range::any(), 0);
  v.vec("high", c.high, "gain units", "uniform: upper corner of the box", Range::any(), 0);
  v.vec("gains", c.gains, "gain units", "fixed: the initial gains", Range::any(), 0);
  v.vec("stab_low", c.stab_low, "gain units", "random_stabilising: lower corner of the proposal box", Range::any(), 0);
  v.vec("stab_high", c.stab_high, "gain units", "random_stabilising: upper corner of the proposal box", Range::any(),
        0);
}

template <class V>
void describe(ProtocolConfig& c, V& v) {
  v.field("episodes", c.episodes, "episodes", "training episodes per repeat", Range::non_negative());
  v.field("episodes_per_update", c.episodes_per_update, "episodes",
          "training episodes per gradient estimate and update", Range::closed(1, 1000000));
  v.field("train_steps", c.train_steps, "steps", "N of a training episode", Range::closed(1, 10000000));
  v.field("eval_every", c.eval_every, "episodes",
          "training episodes between evaluations of the noise-free controller (one also at episode 0)",
          Range::closed(1, 1000000000));
  v.field("test_episodes", c.test_episodes, "episodes",
          "episodes of one evaluation, from a fixed test set drawn once per repeat", Range::closed(1, 1000000));
  v.field("test_steps", c.test_steps, "steps", "N of a test episode", Range::closed(1, 10000000));
  v.field("repeats", c.repeats, "runs", "independent learning runs (seeds)", Range::closed(1, 100000));
  v.field("seed", c.seed, "1", "root seed; every random stream is derived from it", Range::any());
  v.section("start", c.start, "start-state distribution");
}

template <class V>
void describe(Config& c, V& v) {
  v.section("plant", c.plant, "the cart-pole plant (Appendix VI, Section III-A)");
  v.section("policy", c.policy, "the linear policy u = theta^T x + eps");
  v.section("estimator", c.estimator, "gradient estimator");
  v.section("updater", c.updater, "parameter update rule");
  v.section("init", c.init, "initial controllers");
  v.section("protocol", c.protocol, "experimental protocol (Section III-B)");
}

}  // namespace pgbench
