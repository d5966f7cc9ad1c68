#include "experiment/learn.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>

#include "core/rng.hpp"
#include "estimators/estimator.hpp"
#include "experiment/evaluate.hpp"
#include "experiment/rollout.hpp"
#include "experiment/setup.hpp"
#include "registry.hpp"

namespace pgbench {

namespace {
bool bitwise_equal(const Vec4& a, const Vec4& b) {
  for (int i = 0; i < 4; ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}
}  // namespace

std::uint64_t repeat_seed(std::uint64_t root, std::uint64_t repeat) { return derive_seed(root, {repeat}); }

TestSet make_test_set(const ProtocolConfig& protocol, std::uint64_t repeat) {
  TestSet t;
  Rng rng(derive_seed(protocol.seed, {repeat, kStreamTestStarts}));
  t.starts = draw_starts(protocol.start, protocol.test_episodes, rng);
  for (std::size_t i = 0; i < t.starts.size(); ++i)
    t.noise_seeds.push_back(derive_seed(protocol.seed, {repeat, kStreamTestNoise, i}));
  return t;
}

std::vector<int> evaluation_points(const ProtocolConfig& p) {
  std::vector<int> v;
  for (std::int64_t e = 0; e <= p.episodes; e += p.eval_every) v.push_back(static_cast<int>(e));
  if (v.back() != p.episodes) v.push_back(p.episodes);  // the end of the run is always evaluated
  return v;
}

RunResult run_learning(const Config& cfg, int repeat, std::atomic<std::int64_t>* episodes_done,
                       const std::atomic<bool>* stop) {
  const auto rep = static_cast<std::uint64_t>(repeat);
  const std::uint64_t root = cfg.protocol.seed;
  const auto plant = make_plant(cfg.plant);
  const auto estimator = make_estimator(cfg);
  const auto updater = make_updater(cfg);

  RunResult r;
  r.repeat = repeat;
  r.seed = repeat_seed(root, rep);

  // initial controller (and sigma, when it is learned)
  Rng init_rng(derive_seed(root, {rep, kStreamInit}));
  const Vec4 gains0 = draw_initial_gains(cfg, init_rng);
  const bool with_sigma = cfg.policy.learn_sigma && estimator->stochastic();
  Vec params(with_sigma ? 5 : 4);
  params.head<4>() = gains0;
  if (with_sigma) params[4] = cfg.policy.sigma;
  r.initial_params = params;
  updater->reset(params);

  const TestSet test = make_test_set(cfg.protocol, rep);
  const int per_update = estimator->episodes();
  std::vector<Trajectory> batch;
  // the last evaluation: a test cost is a pure function of the gains, since the starts and the
  // test noise streams are fixed per repeat, so unchanged gains (a diverged run, a zero step)
  // reuse it exactly
  bool have_last = false;
  Vec4 last_gains = Vec4::Zero();
  double last_cost = 0.0;
  int used = 0;
  int update = 0;
  for (int point : evaluation_points(cfg.protocol)) {
    if (stop && stop->load(std::memory_order_relaxed)) {
      r.stopped = true;
      break;
    }
    // every update whose episodes end at or before this evaluation point
    while (!r.diverged && static_cast<std::int64_t>(used) + per_update <= point) {
      const EpisodeSource source(cfg.protocol.start, root, rep, static_cast<std::uint64_t>(update));
      const auto specs = estimator->design(params, source);
      rollout(*plant, specs, cfg.protocol.train_steps, true, batch);
      const GradientEstimate est = estimator->estimate(params, specs, batch);
      if (est.gradient.allFinite()) updater->update(params, est.gradient, est.value);
      if (with_sigma) params[4] = std::max(params[4], cfg.policy.sigma_min);
      used += per_update;
      ++update;
      if (episodes_done) episodes_done->fetch_add(per_update, std::memory_order_relaxed);
      if (!est.gradient.allFinite() || !params.allFinite()) {
        r.diverged = true;
        r.diverged_at_episode = used;
      }
    }
    // a non-finite controller counts as failing at the first step of every test episode
    double cost = step_reward(Region::kFailed, 0, cfg.protocol.test_steps);
    if (params.allFinite()) {
      const Vec4 gains = gains_of(params);
      if (have_last && bitwise_equal(gains, last_gains)) {
        cost = last_cost;
      } else {
        cost = evaluate_controller(*plant, gains, test.starts, test.noise_seeds, cfg.protocol.test_steps).mean_cost;
        have_last = true;
        last_gains = gains;
        last_cost = cost;
      }
    }
    r.eval_episodes.push_back(point);
    r.eval_costs.push_back(cost);
  }
  if (episodes_done && r.diverged) episodes_done->fetch_add(cfg.protocol.episodes - used, std::memory_order_relaxed);
  r.final_params = params;
  r.updates = update;
  r.episodes_used = used;
  return r;
}

}  // namespace pgbench
