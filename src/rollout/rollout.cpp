#include "rollout/rollout.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <utility>

#include "core/simd.hpp"

namespace pgbench {

namespace {

std::atomic<std::uint64_t> g_plant_steps{0}, g_steps_skipped{0};

// The early exit (Plant::settled_set): a running lane is tested against its settled set after
// every kSettleEvery-th step (a later exit skips fewer steps and changes no number), and a set is
// searched for a run of specs with one deterministic policy only when the run has at least
// kSettleMinSteps episode-steps (a search costs about 15 us, some 3,000 plant steps).
constexpr int kSettleEvery = 4;
constexpr std::size_t kSettleMinSteps = 8192;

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

// in_i = [|U_i x_i|^2 <= level_i] for lanes [0, n), U_i upper triangular with its entries packed
// row by row (entry k of lane i at k * stride + i), in SettledSet::contains' arithmetic; returns
// how many are in. A lane without a set has level -1.
template <std::size_t D>
[[gnu::always_inline]] inline std::size_t settled_fixed(std::size_t n, std::size_t stride, std::size_t dim,
                                                        const double* __restrict u, const double* __restrict level,
                                                        const double* __restrict x, std::uint64_t* __restrict in) {
  const std::size_t d = D > 0 ? D : dim;
  std::uint64_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double v = 0.0;
    std::size_t k = 0;
    for (std::size_t r = 0; r < d; ++r) {
      double acc = u[k * stride + i] * x[r * stride + i];
      ++k;
      for (std::size_t j = r + 1; j < d; ++j, ++k) acc = acc + u[k * stride + i] * x[j * stride + i];
      v = v + acc * acc;
    }
    const std::uint64_t yes = static_cast<std::uint64_t>(v <= level[i]);
    in[i] = yes;
    count += yes;
  }
  return static_cast<std::size_t>(count);
}

PGBENCH_SIMD_CLONES std::size_t settled_lanes(std::size_t n, std::size_t stride, std::size_t dim,
                                              const double* __restrict u, const double* __restrict level,
                                              const double* __restrict x, std::uint64_t* __restrict in) {
  if (dim == 4) return settled_fixed<4>(n, stride, dim, u, level, x, in);
  return settled_fixed<0>(n, stride, dim, u, level, x, in);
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
  // the lanes' settled sets (early exit): U packed row by row (dim (dim + 1) / 2 entries), the
  // level (-1 without a set), and the test's flags
  std::size_t packed = 0;
  std::vector<double> settle_u, settle_level;
  std::vector<std::uint64_t> settled;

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

  // the arrays of the early exit, once some lane may use them
  void enable_settling() {
    if (!settled.empty()) return;
    packed = dim * (dim + 1) / 2;
    settle_u.assign(packed * stride, 0.0);
    settle_level.assign(stride, -1.0);
    settled.assign(stride, 0);
  }

  // lane i holds nothing: zeros where a fused pass may read it
  void clear(std::size_t i) {
    for (std::size_t k = 0; k < dim; ++k) x.comp(k)[i] = 0.0;
    for (std::size_t c = 0; c < dim * m; ++c) gains[c * stride + i] = 0.0;
    for (std::size_t a = 0; a < m && !offset.empty(); ++a) offset[a * stride + i] = 0.0;
    if (!sigma.empty()) sigma[i] = 0.0;
    ret[i] = 0.0;
    if (!settle_level.empty()) settle_level[i] = -1.0;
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
    if (!settled.empty()) {
      for (std::size_t k = 0; k < packed; ++k) settle_u[k * stride + j] = settle_u[k * stride + i];
      settle_level[j] = settle_level[i];
      settled[j] = settled[i];
    }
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

// The settled sets of a rollout's specs: sets[which[i]] for spec i, or none where which[i] < 0.
struct SpecSets {
  std::vector<SettledSet> sets;
  std::vector<std::ptrdiff_t> which;
};

// Runs specs [lo, hi) (hi - lo <= the block's stride) for their whole horizon; D states and M
// actions known at compile time for the common shape (the recording's loops then unroll), or at
// run time when D = M = 0.
template <std::size_t D, std::size_t M>
void run_block(const Plant& plant, bool fused, std::span<const EpisodeSpec> specs, std::size_t lo, std::size_t hi,
               int steps, bool record, const SpecSets& settle, Block& b, std::vector<Trajectory>& out) {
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
  bool settling = false;
  for (std::size_t i = 0; i < running && !settle.which.empty(); ++i) {
    const std::ptrdiff_t w = settle.which[lo + i];
    if (w < 0) continue;
    const SettledSet& set = settle.sets[static_cast<std::size_t>(w)];
    b.enable_settling();
    std::size_t k = 0;
    for (std::size_t r = 0; r < dim; ++r)
      for (std::size_t j = r; j < dim; ++j, ++k) b.settle_u[k * s + i] = set.u[r * dim + j];
    b.settle_level[i] = set.level;
    settling = true;
  }
  std::uint64_t skipped = 0;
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
    // The lanes flagged in `flags` (count of them) leave with length `length`, failed or not;
    // the last running lane fills each gap.
    const auto leave = [&](const std::vector<std::uint64_t>& flags, std::size_t count, int length, bool failed) {
      for (std::size_t i = 0; count > 0 && i < running;) {
        if (flags[i] == 0) {
          ++i;
          continue;
        }
        Trajectory& tr = out[b.episode[i]];
        tr.failed = failed;
        tr.length = length;
        tr.ret = b.ret[i];
        --count;
        --running;
        if (i != running) b.move(running, i);
        b.clear(running);
      }
    };
    // finished episodes leave
    leave(b.ended, ends, t + 1, true);
    // so do settled ones: every remaining step earns 0, so the return is final
    if (settling && (t + 1) % kSettleEvery == 0 && t + 1 < steps && running > 0) {
      const std::size_t in =
          settled_lanes(running, s, dim, b.settle_u.data(), b.settle_level.data(), b.x.comp(0), b.settled.data());
      skipped += static_cast<std::uint64_t>(in) * static_cast<std::uint64_t>(steps - (t + 1));
      leave(b.settled, in, steps, false);
    }
  }
  if (skipped > 0) g_steps_skipped.fetch_add(skipped, std::memory_order_relaxed);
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
  // the settled sets: one search per run of specs with one deterministic linear policy (no
  // exploration, no offset) on a noise-free plant, when nothing per step is recorded
  SpecSets settle;
  if (!record && plant.settles() && !plant.noisy()) {
    const auto policy_of = [](const EpisodeSpec& e) {
      bool zero_offset = true;
      for (Eigen::Index a = 0; a < e.offset.size(); ++a) zero_offset = zero_offset && e.offset[a] == 0.0;
      return !(e.sigma > 0.0) && zero_offset;
    };
    for (std::size_t i = 0; i < n;) {
      std::size_t j = i + 1;
      while (j < n && bitwise_equal(specs[i].gains, specs[j].gains) && policy_of(specs[j]) == policy_of(specs[i])) ++j;
      if (policy_of(specs[i]) && (j - i) * horizon >= kSettleMinSteps) {
        if (auto set = plant.settled_set(specs[i].gains.data())) {
          if (settle.which.empty()) settle.which.assign(n, -1);
          settle.sets.push_back(std::move(*set));
          std::fill(settle.which.begin() + static_cast<std::ptrdiff_t>(i),
                    settle.which.begin() + static_cast<std::ptrdiff_t>(j),
                    static_cast<std::ptrdiff_t>(settle.sets.size() - 1));
        }
      }
      i = j;
    }
  }
  // blocks of equal size, at most kMaxBlockLanes each
  const bool fused = plant.steps_linear();
  const std::size_t blocks = (n + kMaxBlockLanes - 1) / kMaxBlockLanes, size = (n + blocks - 1) / blocks;
  Block b(size, dim, m, affine, stochastic, plant.noisy(), fused);
  for (std::size_t lo = 0; lo < n; lo += size) {
    const std::size_t hi = std::min(n, lo + size);
    if (dim == 4 && m == 1)
      run_block<4, 1>(plant, fused, specs, lo, hi, steps, record, settle, b, out);
    else
      run_block<0, 0>(plant, fused, specs, lo, hi, steps, record, settle, b, out);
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

std::uint64_t plant_steps_skipped() { return g_steps_skipped.load(std::memory_order_relaxed); }

}  // namespace pgbench
