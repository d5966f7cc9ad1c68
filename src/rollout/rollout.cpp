#include "rollout/rollout.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>

#include "core/simd.hpp"
#include "rollout/blocks.hpp"

namespace pgbench {

namespace {

std::atomic<std::uint64_t> g_plant_steps{0};

// The episodes of a batch as lanes in structure-of-arrays form: component c of lane i at
// array[c * cap + i], cap the batch size. The running episodes are kept packed in lanes
// [0, running): when one ends, the last running lane moves into its place, so the plant always
// steps a dense prefix with every lane busy. Lanes never interact, so the packing order changes
// no result.
struct Lanes {
  std::size_t cap, gains_n, actions_n;
  BatchState s;
  std::vector<double> gains, sigma, offset, eps, action, force, reward, ret;
  std::vector<std::uint8_t> ended;
  std::vector<std::size_t> episode;  // the spec (and output) index of each lane
  std::vector<Rng> explore, noise;

  Lanes(std::size_t n, std::size_t state_dim, std::size_t action_dim)
      : cap(n),
        gains_n(state_dim * action_dim),
        actions_n(action_dim),
        s(state_dim, n),
        gains(gains_n * n),
        sigma(n),
        eps(action_dim * n),
        action(action_dim * n),
        force(action_dim * n),
        reward(n),
        ret(n, 0.0),
        ended(n),
        episode(n) {}

  // lane j takes over lane i's episode
  void move(std::size_t i, std::size_t j) {
    s.move(i, j);
    for (std::size_t c = 0; c < gains_n; ++c) gains[c * cap + j] = gains[c * cap + i];
    sigma[j] = sigma[i];
    for (std::size_t a = 0; a < actions_n && !offset.empty(); ++a) offset[a * cap + j] = offset[a * cap + i];
    for (std::size_t a = 0; a < actions_n; ++a) {
      action[a * cap + j] = action[a * cap + i];
      force[a * cap + j] = force[a * cap + i];
    }
    reward[j] = reward[i];
    ret[j] = ret[i];
    ended[j] = ended[i];
    episode[j] = episode[i];
    if (!explore.empty()) explore[j] = explore[i];
    if (!noise.empty()) noise[j] = noise[i];
  }
};

// u_i = sum_j g_j[i] x_j[i] over D state components, summed in order j = 0, 1, ... (as
// policy_mean); arrays of components at stride `cap`
template <std::size_t D>
[[gnu::always_inline]] inline void policy_fixed(std::size_t n, std::size_t cap, const double* __restrict g,
                                                const double* __restrict x, double* __restrict u) {
  for (std::size_t i = 0; i < n; ++i) {
    double acc = g[i] * x[i];
    for (std::size_t j = 1; j < D; ++j) acc = acc + g[j * cap + i] * x[j * cap + i];
    u[i] = acc;
  }
}

PGBENCH_SIMD_CLONES void policy_lanes(std::size_t n, std::size_t cap, std::size_t dim, const double* __restrict g,
                                      const double* __restrict x, double* __restrict u) {
  switch (dim) {
    case 1:
      return policy_fixed<1>(n, cap, g, x, u);
    case 2:
      return policy_fixed<2>(n, cap, g, x, u);
    case 3:
      return policy_fixed<3>(n, cap, g, x, u);
    case 4:
      return policy_fixed<4>(n, cap, g, x, u);
    case 5:
      return policy_fixed<5>(n, cap, g, x, u);
    case 6:
      return policy_fixed<6>(n, cap, g, x, u);
    default:
      break;
  }
  for (std::size_t i = 0; i < n; ++i) u[i] = g[i] * x[i];
  for (std::size_t j = 1; j < dim; ++j)
    for (std::size_t i = 0; i < n; ++i) u[i] = u[i] + g[j * cap + i] * x[j * cap + i];
}

// ret_i += r_i
PGBENCH_SIMD_CLONES void accumulate_lanes(std::size_t n, const double* __restrict reward, double* __restrict ret) {
  for (std::size_t i = 0; i < n; ++i) ret[i] += reward[i];
}

// The rollout for a plant of D states and M actions, known at compile time for the common
// shapes (every inner loop then unrolls), or at run time when D = M = 0.
template <std::size_t D, std::size_t M>
void rollout_impl(const Plant& plant, std::span<const EpisodeSpec> specs, int steps, bool record,
                  std::vector<Trajectory>& out) {
  const std::size_t n = specs.size();
  const std::size_t dim = D > 0 ? D : plant.spec().state_dim(), m = M > 0 ? M : plant.spec().action_dim();
  out.assign(n, Trajectory{});
  Lanes l(n, dim, m);
  bool stochastic = false;
  bool affine = false;  // some episode has a constant action term
  for (const auto& e : specs) {
    stochastic = stochastic || e.sigma > 0.0;
    affine = affine || e.offset.size() > 0;
  }
  if (affine) l.offset.assign(m * n, 0.0);
  if (stochastic) l.explore.reserve(n);
  if (plant.noisy()) l.noise.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const EpisodeSpec& e = specs[i];
    assert(e.start.size() == dim && static_cast<std::size_t>(e.gains.size()) == dim * m);
    l.s.set(i, e.start);
    for (std::size_t c = 0; c < dim * m; ++c) l.gains[c * n + i] = e.gains[static_cast<Eigen::Index>(c)];
    l.sigma[i] = e.sigma;
    assert(e.offset.size() == 0 || static_cast<std::size_t>(e.offset.size()) == m);
    for (std::size_t a = 0; a < static_cast<std::size_t>(e.offset.size()); ++a)
      l.offset[a * n + i] = e.offset[static_cast<Eigen::Index>(a)];
    l.episode[i] = i;
    if (stochastic) l.explore.emplace_back(e.policy_seed);
    if (plant.noisy()) l.noise.emplace_back(e.plant_seed);
  }
  size_trajectories(specs, dim, m, steps, record, out);
  std::size_t running = n;
  int t = 0;
  const StepOutput step_out{l.force.data(), l.reward.data(), l.ended.data()};
  std::vector<double*> eps_rows;  // multi-action plants only
  if (m > 1)
    for (std::size_t a = 0; a < m; ++a) eps_rows.push_back(l.eps.data() + a * n);
  for (; t < steps && running > 0; ++t) {
    // actions: u = K x (+ u_0) (+ sigma eps)
    for (std::size_t a = 0; a < m; ++a)
      policy_lanes(running, n, dim, l.gains.data() + a * dim * n, l.s.comp(0), l.action.data() + a * n);
    if (affine)
      for (std::size_t a = 0; a < m; ++a) accumulate_lanes(running, l.offset.data() + a * n, l.action.data() + a * n);
    if (stochastic) {
      // every lane draws (a lane with sigma = 0 uses its exploration stream for nothing else)
      if (m == 1)
        normal_lanes(l.explore.data(), running, l.eps.data());
      else
        normal_lanes(l.explore.data(), running, std::span<double* const>(eps_rows));
      for (std::size_t a = 0; a < m; ++a) {
        double* u = l.action.data() + a * n;
        const double* e = l.eps.data() + a * n;
        for (std::size_t i = 0; i < running; ++i)
          if (l.sigma[i] > 0.0) u[i] = u[i] + l.sigma[i] * e[i];
      }
    }
    // one control interval for the running lanes, with the plant's rewards and ends
    std::size_t ends =
        plant.step_lanes(l.s, running, l.action.data(), l.noise.empty() ? nullptr : l.noise.data(), t, steps, step_out);
    accumulate_lanes(running, l.reward.data(), l.ret.data());
    if (record) {
      const auto ti = static_cast<std::size_t>(t);
      for (std::size_t i = 0; i < running; ++i) {
        Trajectory& tr = out[l.episode[i]];
        double* x = tr.states.data() + (ti + 1) * dim;
        for (std::size_t k = 0; k < dim; ++k) x[k] = l.s.comp(k)[i];
        for (std::size_t a = 0; a < m; ++a) {
          tr.actions[ti * m + a] = l.action[a * n + i];
          tr.forces[ti * m + a] = l.force[a * n + i];
        }
        tr.rewards[ti] = l.reward[i];
      }
    }
    // finished episodes leave; the last running lane fills the gap
    for (std::size_t i = 0; ends > 0 && i < running;) {
      if (l.ended[i] == 0) {
        ++i;
        continue;
      }
      Trajectory& tr = out[l.episode[i]];
      tr.failed = true;
      tr.length = t + 1;
      tr.ret = l.ret[i];
      --ends;
      --running;
      if (i != running) l.move(running, i);
    }
  }
  for (std::size_t i = 0; i < running; ++i) {
    Trajectory& tr = out[l.episode[i]];
    tr.length = t;
    tr.ret = l.ret[i];
  }
  g_plant_steps.fetch_add(cut_trajectories(record, out), std::memory_order_relaxed);
}

}  // namespace

void size_trajectories(std::span<const EpisodeSpec> specs, std::size_t dim, std::size_t m, int steps, bool record,
                       std::vector<Trajectory>& out) {
  const auto cap = static_cast<std::size_t>(steps);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    Trajectory& tr = out[i];
    tr.state_dim = dim;
    tr.action_dim = m;
    if (!record) continue;
    // sized for the longest episode, written by index, cut to length at the end
    tr.states.resize((cap + 1) * dim);
    tr.actions.resize(cap * m);
    tr.forces.resize(cap * m);
    tr.rewards.resize(cap);
    std::copy(specs[i].start.begin(), specs[i].start.end(), tr.states.begin());
  }
}

std::uint64_t cut_trajectories(bool record, std::vector<Trajectory>& out) {
  std::uint64_t taken = 0;
  for (Trajectory& tr : out) {
    const auto len = static_cast<std::size_t>(tr.length);
    taken += len;
    if (!record) continue;
    tr.states.resize((len + 1) * tr.state_dim);
    tr.actions.resize(len * tr.action_dim);
    tr.forces.resize(len * tr.action_dim);
    tr.rewards.resize(len);
  }
  return taken;
}

void rollout(const Plant& plant, std::span<const EpisodeSpec> specs, int steps, bool record,
             std::vector<Trajectory>& out) {
  if (plant.steps_linear()) {
    g_plant_steps.fetch_add(rollout_blocks(plant, specs, steps, record, out), std::memory_order_relaxed);
    return;
  }
  const std::size_t dim = plant.spec().state_dim(), m = plant.spec().action_dim();
  if (dim == 4 && m == 1) return rollout_impl<4, 1>(plant, specs, steps, record, out);
  rollout_impl<0, 0>(plant, specs, steps, record, out);
}

std::uint64_t plant_steps_taken() { return g_plant_steps.load(std::memory_order_relaxed); }

}  // namespace pgbench
