#include "rollout/rollout.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <utility>

#include "core/simd.hpp"

namespace pgbench {

namespace {

std::atomic<std::uint64_t> g_plant_steps{0};

// u_i = sum_j g_j[i] x_j[i] over D state components, summed in order j = 0, 1, ... (as
// policy_mean); arrays of components at stride `stride`
template <std::size_t D>
[[gnu::always_inline]] inline void policy_fixed(std::size_t n, std::size_t stride, const double* __restrict g,
                                                const double* __restrict x, double* __restrict u) {
  for (std::size_t i = 0; i < n; ++i) {
    double acc = g[i] * x[i];
    for (std::size_t j = 1; j < D; ++j) acc = acc + g[j * stride + i] * x[j * stride + i];
    u[i] = acc;
  }
}

PGBENCH_SIMD_CLONES void policy_lanes(std::size_t n, std::size_t stride, std::size_t dim, const double* __restrict g,
                                      const double* __restrict x, double* __restrict u) {
  switch (dim) {
    case 1:
      return policy_fixed<1>(n, stride, g, x, u);
    case 2:
      return policy_fixed<2>(n, stride, g, x, u);
    case 3:
      return policy_fixed<3>(n, stride, g, x, u);
    case 4:
      return policy_fixed<4>(n, stride, g, x, u);
    case 5:
      return policy_fixed<5>(n, stride, g, x, u);
    case 6:
      return policy_fixed<6>(n, stride, g, x, u);
    default:
      break;
  }
  for (std::size_t i = 0; i < n; ++i) u[i] = g[i] * x[i];
  for (std::size_t j = 1; j < dim; ++j)
    for (std::size_t i = 0; i < n; ++i) u[i] = u[i] + g[j * stride + i] * x[j * stride + i];
}

// y_i += v_i
PGBENCH_SIMD_CLONES void add_lanes(std::size_t n, const double* __restrict v, double* __restrict y) {
  for (std::size_t i = 0; i < n; ++i) y[i] += v[i];
}

// The lanes of one block in structure-of-arrays form, component c of lane i at c * stride + i.
// The running episodes are packed in lanes [0, running): when one ends, the last running lane
// moves into its place, so the plant always steps a dense prefix with every lane busy. The lanes
// behind them hold zeros in the state, the gains, the offset and sigma, which a fused pass may
// step and ignore (LinearBlock). Lanes never interact, so neither the blocks nor the packing
// order change a result.
struct Block {
  std::size_t stride, dim, m;
  BatchState x, x_next;  // x_next: the fused pass's output, swapped with x after each step
  std::vector<double> ret, ret_next, gains, offset, sigma, eps, action, applied, reward;
  std::vector<std::uint64_t> ended;
  std::vector<std::size_t> episode;  // the spec (and output) index of each lane
  RngLanes explore, noise;

  Block(std::size_t lanes, std::size_t state_dim, std::size_t action_dim, bool affine, bool stochastic, bool noisy,
        bool fused)
      : stride((lanes + LinearBlock::kPad - 1) / LinearBlock::kPad * LinearBlock::kPad),
        dim(state_dim),
        m(action_dim),
        x(dim, stride),
        x_next(fused ? dim : 0, fused ? stride : 0),
        ret(stride),
        ret_next(fused ? stride : 0),
        gains(dim * m * stride),
        offset(affine ? m * stride : 0),
        sigma(stochastic ? stride : 0),
        eps(stochastic ? m * stride : 0),
        action(m * stride),
        applied(m * stride),
        reward(stride),
        ended(stride),
        episode(stride),
        explore(stochastic ? stride : 0),
        noise(noisy ? stride : 0) {}

  // lane i holds nothing: zeros where a fused pass may read it
  void clear(std::size_t i) {
    for (std::size_t k = 0; k < dim; ++k) x.comp(k)[i] = 0.0;
    for (std::size_t c = 0; c < dim * m; ++c) gains[c * stride + i] = 0.0;
    for (std::size_t a = 0; a < m && !offset.empty(); ++a) offset[a * stride + i] = 0.0;
    if (!sigma.empty()) sigma[i] = 0.0;
    ret[i] = 0.0;
  }
  // lane j takes over lane i's episode
  void move(std::size_t i, std::size_t j) {
    x.move(i, j);
    for (std::size_t c = 0; c < dim * m; ++c) gains[c * stride + j] = gains[c * stride + i];
    for (std::size_t a = 0; a < m && !offset.empty(); ++a) offset[a * stride + j] = offset[a * stride + i];
    if (!sigma.empty()) sigma[j] = sigma[i];
    ret[j] = ret[i];
    ended[j] = ended[i];
    episode[j] = episode[i];
    if (explore.capacity() > 0) explore.move(i, j);
    if (noise.capacity() > 0) noise.move(i, j);
  }

  // One control interval of the running lanes [0, n) under the plant's fused pass: the policy
  // and the step in one loop, the states and returns into x_next and ret_next, then swapped in.
  std::size_t step_fused(const Plant& plant, std::size_t n, int t, int steps) {
    LinearBlock lb;
    lb.n = n;
    lb.stride = stride;
    lb.x = x.comp(0);
    lb.ret = ret.data();
    lb.gains = gains.data();
    lb.offset = offset.empty() ? nullptr : offset.data();
    lb.sigma = sigma.empty() ? nullptr : sigma.data();
    lb.eps = eps.empty() ? nullptr : eps.data();
    lb.noise = noise.capacity() > 0 ? &noise : nullptr;
    lb.x_next = x_next.comp(0);
    lb.ret_next = ret_next.data();
    lb.action = action.data();
    lb.applied = applied.data();
    lb.reward = reward.data();
    lb.ended = ended.data();
    const std::size_t ends = plant.step_linear(lb, t, steps);
    std::swap(x, x_next);
    std::swap(ret, ret_next);
    return ends;
  }

  // One control interval of the running lanes [0, n), pass by pass: the engine's policy
  // u = K x (+ u_0) (+ sigma eps), then the plant's step of the states in place, then the return.
  std::size_t step_plain(const Plant& plant, std::size_t n, int t, int steps) {
    for (std::size_t a = 0; a < m; ++a)
      policy_lanes(n, stride, dim, gains.data() + a * dim * stride, x.comp(0), action.data() + a * stride);
    for (std::size_t a = 0; a < m && !offset.empty(); ++a)
      add_lanes(n, offset.data() + a * stride, action.data() + a * stride);
    for (std::size_t a = 0; a < m && !sigma.empty(); ++a) {
      double* u = action.data() + a * stride;
      const double* e = eps.data() + a * stride;
      for (std::size_t i = 0; i < n; ++i)
        if (sigma[i] > 0.0) u[i] = u[i] + sigma[i] * e[i];
    }
    const StepOutput out{applied.data(), reward.data(), ended.data()};
    const std::size_t ends =
        plant.step_lanes(x, n, action.data(), noise.capacity() > 0 ? &noise : nullptr, t, steps, out);
    add_lanes(n, reward.data(), ret.data());
    return ends;
  }
};

// Runs specs [lo, hi) (hi - lo <= the block's stride) for their whole horizon; D states and M
// actions known at compile time for the common shape (the recording's loops then unroll), or at
// run time when D = M = 0.
template <std::size_t D, std::size_t M>
void run_block(const Plant& plant, bool fused, std::span<const EpisodeSpec> specs, std::size_t lo, std::size_t hi,
               int steps, bool record, Block& b, std::vector<Trajectory>& out) {
  const std::size_t dim = D > 0 ? D : b.dim, m = M > 0 ? M : b.m, s = b.stride;
  std::size_t running = hi - lo;
  for (std::size_t i = 0; i < s; ++i) b.clear(i);
  for (std::size_t i = 0; i < running; ++i) {
    const EpisodeSpec& e = specs[lo + i];
    b.x.set(i, e.start);
    for (std::size_t c = 0; c < dim * m; ++c) b.gains[c * s + i] = e.gains[static_cast<Eigen::Index>(c)];
    for (std::size_t a = 0; a < static_cast<std::size_t>(e.offset.size()); ++a)
      b.offset[a * s + i] = e.offset[static_cast<Eigen::Index>(a)];
    if (!b.sigma.empty()) {
      b.sigma[i] = e.sigma;
      b.explore.set(i, Rng(e.policy_seed));
    }
    if (b.noise.capacity() > 0) b.noise.set(i, Rng(e.plant_seed));
    b.episode[i] = lo + i;
  }
  int t = 0;
  for (; t < steps && running > 0; ++t) {
    // every lane draws its exploration (a lane with sigma = 0 uses its stream for nothing else),
    // action by action
    if (!b.sigma.empty()) normal_lanes(b.explore, running, m, s, b.eps.data());
    std::size_t ends = fused ? b.step_fused(plant, running, t, steps) : b.step_plain(plant, running, t, steps);
    if (record) {
      const auto ti = static_cast<std::size_t>(t);
      for (std::size_t i = 0; i < running; ++i) {
        Trajectory& tr = out[b.episode[i]];
        double* xs = tr.states.data() + (ti + 1) * dim;
        for (std::size_t k = 0; k < dim; ++k) xs[k] = b.x.comp(k)[i];
        for (std::size_t a = 0; a < m; ++a) {
          tr.actions[ti * m + a] = b.action[a * s + i];
          tr.forces[ti * m + a] = b.applied[a * s + i];
        }
        tr.rewards[ti] = b.reward[i];
      }
    }
    // finished episodes leave; the last running lane fills the gap
    for (std::size_t i = 0; ends > 0 && i < running;) {
      if (b.ended[i] == 0) {
        ++i;
        continue;
      }
      Trajectory& tr = out[b.episode[i]];
      tr.failed = true;
      tr.length = t + 1;
      tr.ret = b.ret[i];
      --ends;
      --running;
      if (i != running) b.move(running, i);
      b.clear(running);
    }
  }
  for (std::size_t i = 0; i < running; ++i) {
    Trajectory& tr = out[b.episode[i]];
    tr.length = t;
    tr.ret = b.ret[i];
  }
}

}  // namespace

void rollout(const Plant& plant, std::span<const EpisodeSpec> specs, int steps, bool record,
             std::vector<Trajectory>& out) {
  const std::size_t n = specs.size();
  const std::size_t dim = plant.spec().state_dim(), m = plant.spec().action_dim();
  out.assign(n, Trajectory{});
  if (n == 0) return;
  bool stochastic = false, affine = false;
  for (const auto& e : specs) {
    assert(e.start.size() == dim && static_cast<std::size_t>(e.gains.size()) == dim * m);
    assert(e.offset.size() == 0 || static_cast<std::size_t>(e.offset.size()) == m);
    stochastic = stochastic || e.sigma > 0.0;
    affine = affine || e.offset.size() > 0;
  }
  const auto horizon = static_cast<std::size_t>(std::max(steps, 0));
  for (std::size_t i = 0; i < n; ++i) {
    Trajectory& tr = out[i];
    tr.state_dim = dim;
    tr.action_dim = m;
    if (!record) continue;
    // sized for the longest episode, written by index, cut to length at the end
    tr.states.resize((horizon + 1) * dim);
    tr.actions.resize(horizon * m);
    tr.forces.resize(horizon * m);
    tr.rewards.resize(horizon);
    std::copy(specs[i].start.begin(), specs[i].start.end(), tr.states.begin());
  }
  // blocks of equal size, at most kMaxBlockLanes each
  const bool fused = plant.steps_linear();
  const std::size_t blocks = (n + kMaxBlockLanes - 1) / kMaxBlockLanes, size = (n + blocks - 1) / blocks;
  Block b(size, dim, m, affine, stochastic, plant.noisy(), fused);
  for (std::size_t lo = 0; lo < n; lo += size) {
    const std::size_t hi = std::min(n, lo + size);
    if (dim == 4 && m == 1)
      run_block<4, 1>(plant, fused, specs, lo, hi, steps, record, b, out);
    else
      run_block<0, 0>(plant, fused, specs, lo, hi, steps, record, b, out);
  }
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
  g_plant_steps.fetch_add(taken, std::memory_order_relaxed);
}

std::uint64_t plant_steps_taken() { return g_plant_steps.load(std::memory_order_relaxed); }

}  // namespace pgbench
