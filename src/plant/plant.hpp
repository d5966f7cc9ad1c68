#pragma once
// The plant interface: a batch of episodes stepped in lockstep, in structure-of-arrays form.
// A plant knows nothing of learning; policies, rewards over time and threading live outside.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/rng.hpp"

namespace pgbench {

inline constexpr int kStateDim = 4;
// x = (angle [rad], angular velocity [rad/s], cart position [m], cart velocity [m/s])
using State = std::array<double, kStateDim>;

// Per-episode state of a batch, one array per component (structure of arrays).
struct BatchState {
  std::vector<double> angle, omega, pos, vel;
  explicit BatchState(std::size_t n = 0) : angle(n), omega(n), pos(n), vel(n) {}
  std::size_t size() const { return angle.size(); }
  State get(std::size_t i) const { return {angle[i], omega[i], pos[i], vel[i]}; }
  void set(std::size_t i, const State& x) {
    angle[i] = x[0];
    omega[i] = x[1];
    pos[i] = x[2];
    vel[i] = x[3];
  }
};

// How a state is judged after a step (Section III-A).
enum class Region : std::uint8_t { kFailed, kTarget, kOther };

class Plant {
 public:
  virtual ~Plant() = default;
  // Advances every episode i with active[i] != 0 by one control interval under the applied
  // force force[i] (already clipped), then adds the plant noise drawn from noise[i].
  virtual void step(BatchState& s, const double* force, const std::uint8_t* active, Rng* noise) const = 0;
  // The force the plant receives for a commanded action u (clipping).
  virtual double applied_force(double u) const = 0;
  virtual Region judge(const State& x) const = 0;
  virtual bool noisy() const = 0;

  // Batched forms of the above for the dense prefix [0, n) of a batch, every lane running: the
  // hot path of rollout, which keeps its running episodes packed at the front. The defaults
  // loop over the per-episode forms; CartPole overrides them with vectorised loops.
  // step_lanes: one control interval under force[i], then plant noise from noise[i].
  virtual void step_lanes(BatchState& s, std::size_t n, const double* force, Rng* noise) const;
  // f[i] = applied_force(u[i])
  virtual void applied_force_lanes(const double* u, double* f, std::size_t n) const;
  // out[i] = judge(s.get(i))
  virtual void judge_lanes(const BatchState& s, std::size_t n, Region* out) const;
};

inline void Plant::step_lanes(BatchState& s, std::size_t n, const double* force, Rng* noise) const {
  std::vector<std::uint8_t> active(s.size(), 0);
  std::fill(active.begin(), active.begin() + static_cast<std::ptrdiff_t>(n), std::uint8_t{1});
  step(s, force, active.data(), noise);
}
inline void Plant::applied_force_lanes(const double* u, double* f, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) f[i] = applied_force(u[i]);
}
inline void Plant::judge_lanes(const BatchState& s, std::size_t n, Region* out) const {
  for (std::size_t i = 0; i < n; ++i) out[i] = judge(s.get(i));
}

// The reward of a step t (0-based) of an N-step episode whose resulting state lies in `region`:
// -2 (N - t) on failure (the episode then stops), 0 in the target, -1 otherwise.
inline double step_reward(Region region, int t, int n) {
  switch (region) {
    case Region::kFailed:
      return -2.0 * static_cast<double>(n - t);
    case Region::kTarget:
      return 0.0;
    case Region::kOther:
      break;
  }
  return -1.0;
}

}  // namespace pgbench
