#pragma once
// The plant interface: a batch of episodes stepped in lockstep, in structure-of-arrays form.
// A plant declares its dimensions, names and units at run time (PlantSpec), draws its start
// states and judges its own rewards; policies, returns over time and threading live outside.
// Every plant puts its equilibrium (the state the controllers regulate to) at the origin.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "plant/settle.hpp"
#include "stats/level.hpp"

namespace pgbench {

// One state of a plant, spec().state_dim() components.
using State = std::vector<double>;

// What a plant is, for everything outside it: dimensions, and the names and units of the state
// and action components (CSV headers, flags, docs).
struct PlantSpec {
  std::vector<std::string> state_names, state_units;    // one per state component
  std::vector<std::string> action_names, action_units;  // one per action component
  std::size_t state_dim() const { return state_names.size(); }
  std::size_t action_dim() const { return action_names.size(); }
  // The index of a state component by name; state_dim() when there is none.
  std::size_t state_index(const std::string& name) const;
};

// The states of a batch: component k of lane i at comp(k)[i] (dim x lanes, structure of arrays).
class BatchState {
 public:
  BatchState() = default;
  BatchState(std::size_t dim, std::size_t lanes) : dim_(dim), n_(lanes), x_(dim * lanes) {}
  std::size_t dim() const { return dim_; }
  std::size_t size() const { return n_; }
  double* comp(std::size_t k) { return x_.data() + k * n_; }
  const double* comp(std::size_t k) const { return x_.data() + k * n_; }
  State get(std::size_t i) const {
    State x(dim_);
    for (std::size_t k = 0; k < dim_; ++k) x[k] = x_[k * n_ + i];
    return x;
  }
  void set(std::size_t i, const double* x) {
    for (std::size_t k = 0; k < dim_; ++k) x_[k * n_ + i] = x[k];
  }
  void set(std::size_t i, const State& x) { set(i, x.data()); }
  // lane `to` takes lane `from`'s state
  void move(std::size_t from, std::size_t to) {
    for (std::size_t k = 0; k < dim_; ++k) x_[k * n_ + to] = x_[k * n_ + from];
  }

 private:
  std::size_t dim_ = 0, n_ = 0;
  std::vector<double> x_;
};

// The outcome of one control interval for lanes [0, n) of a batch.
struct StepOutput {
  double* applied;       // action_dim x lanes (stride BatchState::size()): the action the plant received (e.g. clipped)
  double* reward;        // n: the reward of the step, the plant's own
  std::uint64_t* ended;  // n: 1 when the episode ends with this step (failure), else 0
};

// One block of a closed-loop rollout under the linear policy u = K x (+ u_0) (+ sigma eps), for
// Plant::step_linear: arrays of `stride` lanes each, component c of lane i at c * stride + i.
// Lanes [0, n) run. The step may compute lanes up to n rounded up to kPad and ignore them, so
// stride is at least that, and those lanes hold zeros in x, gains, offset and sigma.
struct LinearBlock {
  static constexpr std::size_t kPad = 8;  // lanes of the widest vector (AVX-512)
  std::size_t n = 0, stride = 0;
  const double* x = nullptr;       // state_dim x stride: the states before the step
  const double* ret = nullptr;     // the returns so far
  const double* gains = nullptr;   // action_dim * state_dim x stride: K's entry (a, j) at row a * state_dim + j
  const double* offset = nullptr;  // action_dim x stride: u_0; nullptr when no lane has one
  const double* sigma = nullptr;   // the exploration sigma; nullptr when no lane explores
  const double* eps = nullptr;     // action_dim x stride: this step's exploration normals (with sigma)
  RngLanes* noise = nullptr;       // the lanes' plant-noise engines, when noisy()
  double* x_next = nullptr;        // state_dim x stride: the states after the step
  double* ret_next = nullptr;      // ret + this step's reward
  double* action = nullptr;        // action_dim x stride: the commanded u
  double* applied = nullptr;       // action_dim x stride: the action the plant received
  double* reward = nullptr;        // the step's reward
  std::uint64_t* ended = nullptr;  // 1 when the episode ends with this step, else 0 (64 bits, as the
                                   // doubles beside it, so that one vector holds as many lanes of each)
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual const PlantSpec& spec() const = 0;
  // Whether step_lanes adds random plant noise (it then draws from engine i of `noise` for lane i).
  virtual bool noisy() const = 0;
  // A start state from the plant's start distribution, written to x[0 .. state_dim).
  virtual void draw_start(Rng& rng, double* x) const = 0;
  // One control interval, step t (0-based) of an N-step episode, for the dense prefix [0, n) of
  // a batch, every lane running: the commanded actions u (action_dim x lanes, stride s.size(), the batch's capacity)
  // become the applied ones, the state advances in place (plus noise from engine i of `noise`, which is nullptr
  // unless noisy()), and each lane's reward and end are judged. Returns the number of lanes that ended. Never
  // throws; a non-finite state ends its episode. The rollout engine (rollout/rollout.cpp) is its only caller
  // outside the tests (scripts/check-architecture.sh).
  virtual std::size_t step_lanes(BatchState& s, std::size_t n, const double* u, RngLanes* noise, int t, int steps,
                                 const StepOutput& out) const = 0;
  // Whether step_linear is available: a plant capability the engine then chooses over its own
  // policy followed by step_lanes.
  virtual bool steps_linear() const { return false; }
  // One control interval of a block under the linear policy, fused into one pass over the lanes:
  // the policy's actions, the applied ones, the interval, the plant noise, the reward and the
  // end, exactly as the policy's arithmetic followed by step_lanes would give them. Returns the
  // number of lanes [0, n) that ended. Never throws.
  virtual std::size_t step_linear(const LinearBlock& b, int t, int steps) const {
    (void)b;
    (void)t;
    (void)steps;
    return 0;
  }
  // One noise-free control interval of one state under the applied action f (the scalar
  // reference path): used for linearisations and tests, not for learning.
  virtual void interval(const double* x, const double* f, double* next) const = 0;
  // interval() with any term that is not differentiable at rest left out (the double pole's
  // Coulomb cart friction, mu_c sgn(xdot)): what linearisations differentiate. The default is
  // interval() itself.
  virtual void smooth_interval(const double* x, const double* f, double* next) const { interval(x, f, next); }
  // The early exit of settled episodes (docs/performance.md#early-exit): whether settled_set may
  // give a set at all (a cheap test, before any certificate is searched). A plant offers it only
  // where every step inside the set earns exactly 0 and the exit is switched on.
  virtual bool settles() const { return false; }
  // A set that the noise-free closed loop under u = K x (gains row-major, action_dim x state_dim)
  // never leaves and on which every step earns 0, certified for these gains (plant/settle.hpp),
  // or nullopt. An episode of the noise-free plant under exactly that policy whose state after a
  // step lies in the set earns 0 for every remaining step, whatever its horizon, so the engine
  // may stop simulating it there.
  virtual std::optional<SettledSet> settled_set(const double* gains) const {
    (void)gains;
    return std::nullopt;
  }
  // The return of an episode that ends at its first step: what a non-finite controller scores.
  virtual double worst_return(int steps) const = 0;
  // Whether a learning run whose mean test return is `test_return` has diverged, given the
  // return `initial_return` of its initial controller on the same test: a diverged run stops
  // learning there and is reported so. A non-finite return always is; a plant whose returns are
  // bounded (the poles: worst_return) declares no other bound.
  virtual bool return_diverged(double test_return, double initial_return) const {
    (void)initial_return;
    return !std::isfinite(test_return);
  }
  // The levels whose first crossing by the mean test return of `test_steps`-step episodes the
  // summaries of a learning run give (protocol.levels replaces them for one run).
  virtual std::vector<Level> levels(int test_steps) const = 0;
  // The exact expected return of an episode of `steps` steps under the noise-free linear policy
  // u = K x (gains row-major, action_dim x state_dim), when the plant knows it in closed form
  // (the LQR's -J(K)); nullopt otherwise.
  virtual std::optional<double> exact_return(const double* gains, int steps) const {
    (void)gains;
    (void)steps;
    return std::nullopt;
  }
};

}  // namespace pgbench
