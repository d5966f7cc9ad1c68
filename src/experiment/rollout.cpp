#include "experiment/rollout.hpp"

#include <atomic>

#include "core/simd.hpp"

namespace pgbench {

namespace {

std::atomic<std::uint64_t> g_plant_steps{0};

// The episodes of a batch as lanes in structure-of-arrays form. The running episodes are kept
// packed in lanes [0, running): when one ends, the last running lane moves into its place, so
// the plant always steps a dense prefix with every lane busy. Lanes never interact, so the
// packing order changes no result.
struct Lanes {
  BatchState s;
  std::vector<double> g0, g1, g2, g3, sigma, eps, action, force, reward, ret;
  std::vector<Region> region;
  std::vector<std::size_t> episode;  // the spec (and output) index of each lane
  std::vector<Rng> explore, noise;

  explicit Lanes(std::size_t n)
      : s(n),
        g0(n),
        g1(n),
        g2(n),
        g3(n),
        sigma(n),
        eps(n),
        action(n),
        force(n),
        reward(n),
        ret(n, 0.0),
        region(n),
        episode(n) {}

  // lane j takes over lane i's episode
  void move(std::size_t i, std::size_t j) {
    s.set(j, s.get(i));
    g0[j] = g0[i];
    g1[j] = g1[i];
    g2[j] = g2[i];
    g3[j] = g3[i];
    sigma[j] = sigma[i];
    action[j] = action[i];
    force[j] = force[i];
    reward[j] = reward[i];
    ret[j] = ret[i];
    region[j] = region[i];
    episode[j] = episode[i];
    if (!explore.empty()) explore[j] = explore[i];
    if (!noise.empty()) noise[j] = noise[i];
  }
};

// u_i = theta_i^T x_i, term by term as policy_mean
PGBENCH_SIMD_CLONES void policy_lanes(std::size_t n, const double* __restrict g0, const double* __restrict g1,
                                      const double* __restrict g2, const double* __restrict g3,
                                      const double* __restrict a, const double* __restrict w,
                                      const double* __restrict p, const double* __restrict v, double* __restrict u) {
  for (std::size_t i = 0; i < n; ++i) u[i] = g0[i] * a[i] + g1[i] * w[i] + g2[i] * p[i] + g3[i] * v[i];
}

// r_i = step_reward(region_i, t, N), ret_i += r_i; returns the number of failed lanes
PGBENCH_SIMD_CLONES std::size_t reward_lanes(std::size_t n, const Region* __restrict region, double penalty,
                                             double* __restrict reward, double* __restrict ret) {
  std::size_t failures = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Region r = region[i];
    reward[i] = r == Region::kFailed ? penalty : (r == Region::kTarget ? 0.0 : -1.0);
    ret[i] += reward[i];
    failures += r == Region::kFailed ? 1U : 0U;
  }
  return failures;
}

}  // namespace

void rollout(const Plant& plant, std::span<const EpisodeSpec> specs, int steps, bool record,
             std::vector<Trajectory>& out) {
  const std::size_t n = specs.size();
  out.assign(n, Trajectory{});
  Lanes l(n);
  bool stochastic = false;
  for (const auto& e : specs) stochastic = stochastic || e.sigma > 0.0;
  if (stochastic) l.explore.reserve(n);
  if (plant.noisy()) l.noise.reserve(n);
  const auto cap = static_cast<std::size_t>(steps);
  for (std::size_t i = 0; i < n; ++i) {
    const EpisodeSpec& e = specs[i];
    l.s.set(i, e.start);
    l.g0[i] = e.gains[0];
    l.g1[i] = e.gains[1];
    l.g2[i] = e.gains[2];
    l.g3[i] = e.gains[3];
    l.sigma[i] = e.sigma;
    l.episode[i] = i;
    if (stochastic) l.explore.emplace_back(e.policy_seed);
    if (plant.noisy()) l.noise.emplace_back(e.plant_seed);
    if (record) {  // sized for the longest episode, written by index, cut to length at the end
      out[i].states.resize(cap + 1);
      out[i].actions.resize(cap);
      out[i].forces.resize(cap);
      out[i].rewards.resize(cap);
      out[i].states[0] = e.start;
    }
  }
  std::size_t running = n;
  int t = 0;
  for (; t < steps && running > 0; ++t) {
    // actions: u = theta^T x (+ sigma eps)
    policy_lanes(running, l.g0.data(), l.g1.data(), l.g2.data(), l.g3.data(), l.s.angle.data(), l.s.omega.data(),
                 l.s.pos.data(), l.s.vel.data(), l.action.data());
    if (stochastic) {
      // every lane draws (a lane with sigma = 0 uses its exploration stream for nothing else)
      normal_lanes(l.explore.data(), running, l.eps.data());
      for (std::size_t i = 0; i < running; ++i)
        if (l.sigma[i] > 0.0) l.action[i] = l.action[i] + l.sigma[i] * l.eps[i];
    }
    plant.applied_force_lanes(l.action.data(), l.force.data(), running);
    // one control interval for the running lanes
    plant.step_lanes(l.s, running, l.force.data(), l.noise.empty() ? nullptr : l.noise.data());
    // rewards, judged on the state after the step
    plant.judge_lanes(l.s, running, l.region.data());
    std::size_t failures =
        reward_lanes(running, l.region.data(), step_reward(Region::kFailed, t, steps), l.reward.data(), l.ret.data());
    if (record) {
      const auto ti = static_cast<std::size_t>(t);
      for (std::size_t i = 0; i < running; ++i) {
        Trajectory& tr = out[l.episode[i]];
        tr.states[ti + 1] = l.s.get(i);
        tr.actions[ti] = l.action[i];
        tr.forces[ti] = l.force[i];
        tr.rewards[ti] = l.reward[i];
      }
    }
    // finished episodes leave; the last running lane fills the gap
    for (std::size_t i = 0; failures > 0 && i < running;) {
      if (l.region[i] != Region::kFailed) {
        ++i;
        continue;
      }
      Trajectory& tr = out[l.episode[i]];
      tr.failed = true;
      tr.length = t + 1;
      tr.ret = l.ret[i];
      --failures;
      --running;
      if (i != running) l.move(running, i);
    }
  }
  for (std::size_t i = 0; i < running; ++i) {
    Trajectory& tr = out[l.episode[i]];
    tr.length = t;
    tr.ret = l.ret[i];
  }
  std::uint64_t taken = 0;
  for (Trajectory& tr : out) {
    const auto len = static_cast<std::size_t>(tr.length);
    taken += len;
    if (!record) continue;
    tr.states.resize(len + 1);
    tr.actions.resize(len);
    tr.forces.resize(len);
    tr.rewards.resize(len);
  }
  g_plant_steps.fetch_add(taken, std::memory_order_relaxed);
}

std::uint64_t plant_steps_taken() { return g_plant_steps.load(std::memory_order_relaxed); }

}  // namespace pgbench
