#include "rollout/blocks.hpp"

#include <algorithm>
#include <cassert>
#include <utility>

namespace pgbench {

namespace {

// The lanes of one block in structure-of-arrays form, component c of lane i at c * stride + i.
// The running episodes are packed in lanes [0, running): when one ends, the last running lane
// moves into its place. The lanes behind them hold zeros in the state, the gains, the offset and
// sigma, which the plant may step and ignore (LinearBlock). Lanes never interact, so neither the
// blocks nor the packing order change a result.
struct Block {
  std::size_t stride, dim, m;
  std::vector<double> x, x_next, ret, ret_next, gains, offset, sigma, eps, action, applied, reward;
  std::vector<std::uint64_t> ended;
  std::vector<std::size_t> episode;  // the spec (and output) index of each lane
  RngLanes explore, noise;

  Block(std::size_t lanes, std::size_t state_dim, std::size_t action_dim, bool affine, bool stochastic, bool noisy)
      : stride((lanes + LinearBlock::kPad - 1) / LinearBlock::kPad * LinearBlock::kPad),
        dim(state_dim),
        m(action_dim),
        x(dim * stride),
        x_next(dim * stride),
        ret(stride),
        ret_next(stride),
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

  // lane i holds nothing: zeros where the plant may read it
  void clear(std::size_t i) {
    for (std::size_t k = 0; k < dim; ++k) x[k * stride + i] = 0.0;
    for (std::size_t c = 0; c < dim * m; ++c) gains[c * stride + i] = 0.0;
    for (std::size_t a = 0; a < m && !offset.empty(); ++a) offset[a * stride + i] = 0.0;
    if (!sigma.empty()) sigma[i] = 0.0;
    ret[i] = 0.0;
  }
  // lane j takes over lane i's episode
  void move(std::size_t i, std::size_t j) {
    for (std::size_t k = 0; k < dim; ++k) x[k * stride + j] = x[k * stride + i];
    for (std::size_t c = 0; c < dim * m; ++c) gains[c * stride + j] = gains[c * stride + i];
    for (std::size_t a = 0; a < m && !offset.empty(); ++a) offset[a * stride + j] = offset[a * stride + i];
    if (!sigma.empty()) sigma[j] = sigma[i];
    ret[j] = ret[i];
    ended[j] = ended[i];
    episode[j] = episode[i];
    if (explore.capacity() > 0) explore.move(i, j);
    if (noise.capacity() > 0) noise.move(i, j);
  }
};

// Runs specs [lo, hi) (hi - lo <= the block's stride) for their whole horizon; D states and M
// actions known at compile time for the common shape (the recording's loops then unroll), or at
// run time when D = M = 0.
template <std::size_t D, std::size_t M>
void run_block(const Plant& plant, std::span<const EpisodeSpec> specs, std::size_t lo, std::size_t hi, int steps,
               bool record, Block& b, std::vector<Trajectory>& out) {
  const std::size_t dim = D > 0 ? D : b.dim, m = M > 0 ? M : b.m, s = b.stride;
  std::size_t running = hi - lo;
  for (std::size_t i = 0; i < s; ++i) b.clear(i);
  for (std::size_t i = 0; i < running; ++i) {
    const EpisodeSpec& e = specs[lo + i];
    for (std::size_t k = 0; k < dim; ++k) b.x[k * s + i] = e.start[k];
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
    for (std::size_t a = 0; a < m && !b.sigma.empty(); ++a) normal_lanes(b.explore, running, b.eps.data() + a * s);
    LinearBlock lb;
    lb.n = running;
    lb.stride = s;
    lb.x = b.x.data();
    lb.ret = b.ret.data();
    lb.gains = b.gains.data();
    lb.offset = b.offset.empty() ? nullptr : b.offset.data();
    lb.sigma = b.sigma.empty() ? nullptr : b.sigma.data();
    lb.eps = b.eps.empty() ? nullptr : b.eps.data();
    lb.noise = b.noise.capacity() > 0 ? &b.noise : nullptr;
    lb.x_next = b.x_next.data();
    lb.ret_next = b.ret_next.data();
    lb.action = b.action.data();
    lb.applied = b.applied.data();
    lb.reward = b.reward.data();
    lb.ended = b.ended.data();
    std::size_t ends = plant.step_linear(lb, t, steps);
    std::swap(b.x, b.x_next);
    std::swap(b.ret, b.ret_next);
    if (record) {
      const auto ti = static_cast<std::size_t>(t);
      for (std::size_t i = 0; i < running; ++i) {
        Trajectory& tr = out[b.episode[i]];
        double* xs = tr.states.data() + (ti + 1) * dim;
        for (std::size_t k = 0; k < dim; ++k) xs[k] = b.x[k * s + i];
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

std::uint64_t rollout_blocks(const Plant& plant, std::span<const EpisodeSpec> specs, int steps, bool record,
                             std::vector<Trajectory>& out) {
  const std::size_t n = specs.size();
  const std::size_t dim = plant.spec().state_dim(), m = plant.spec().action_dim();
  out.assign(n, Trajectory{});
  if (n == 0) return 0;
  bool stochastic = false, affine = false;
  for (const auto& e : specs) {
    assert(e.start.size() == dim && static_cast<std::size_t>(e.gains.size()) == dim * m);
    assert(e.offset.size() == 0 || static_cast<std::size_t>(e.offset.size()) == m);
    stochastic = stochastic || e.sigma > 0.0;
    affine = affine || e.offset.size() > 0;
  }
  size_trajectories(specs, dim, m, steps, record, out);
  // blocks of equal size, at most kMaxBlockLanes each
  const std::size_t blocks = (n + kMaxBlockLanes - 1) / kMaxBlockLanes, size = (n + blocks - 1) / blocks;
  Block b(size, dim, m, affine, stochastic, plant.noisy());
  for (std::size_t lo = 0; lo < n; lo += size) {
    const std::size_t hi = std::min(n, lo + size);
    if (dim == 4 && m == 1)
      run_block<4, 1>(plant, specs, lo, hi, steps, record, b, out);
    else
      run_block<0, 0>(plant, specs, lo, hi, steps, record, b, out);
  }
  return cut_trajectories(record, out);
}

}  // namespace pgbench
