#include "experiment/learn.hpp"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <memory>

#include "core/rng.hpp"
#include "experiment/evaluate.hpp"
#include "experiment/setup.hpp"
#include "methods/method.hpp"
#include "registry/registry.hpp"
#include "rollout/episode_source.hpp"
#include "rollout/rollout.hpp"

namespace pgbench {

std::uint64_t repeat_seed(std::uint64_t root, std::uint64_t repeat) { return derive_seed(root, {repeat}); }

TestSet make_test_set(const ProtocolConfig& protocol, const Plant& plant, std::uint64_t repeat) {
  TestSet t;
  Rng rng(derive_seed(protocol.seed, {repeat, kStreamTestStarts}));
  t.starts = draw_starts(plant, protocol.test_episodes, rng);
  for (std::size_t i = 0; i < t.starts.size(); ++i)
    t.noise_seeds.push_back(derive_seed(protocol.seed, {repeat, kStreamTestNoise, i}));
  return t;
}

std::vector<std::vector<std::size_t>> make_groups(std::size_t n, int threads, std::size_t max_size) {
  std::vector<std::vector<std::size_t>> out;
  if (n == 0) return out;
  const std::size_t t = threads > 0 ? static_cast<std::size_t>(threads) : 1;
  max_size = std::max<std::size_t>(max_size, 1);
  // the fewest groups that respect max_size, rounded up to a multiple of the workers
  std::size_t groups = (n + max_size - 1) / max_size;
  groups = std::min(n, (groups + t - 1) / t * t);
  std::size_t next = 0;
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t size = n / groups + (g < n % groups ? 1 : 0);
    std::vector<std::size_t> group(size);
    for (auto& i : group) i = next++;
    out.push_back(std::move(group));
  }
  return out;
}

std::vector<int> evaluation_points(const ProtocolConfig& p) {
  std::vector<int> v;
  for (std::int64_t e = 0; e <= p.episodes; e += p.eval_every) v.push_back(static_cast<int>(e));
  if (v.back() != p.episodes) v.push_back(p.episodes);  // the end of the run is always evaluated
  return v;
}

namespace {

// One repeat of a group: its result so far and everything that carries over between updates
struct Repeat {
  RunResult r;
  std::unique_ptr<Method> method;
  TestSet test;
  // the last evaluation: a test cost is a pure function of the gains, since the starts and the
  // test noise streams are fixed per repeat, so unchanged gains (a diverged run, a zero step)
  // reuse it exactly
  bool have_last = false;
  Vec last_gains, last_offset;
  double last_cost = 0.0;
  int used = 0;
  int update = 0;
  int per_update = 0;
  // the method failed (MethodFault): the repeat takes no further part
  bool out() const { return r.failed() || r.stopped; }
};

// Reads the method's fault after a call: a stop request marks the repeat stopped (no result),
// any other fault failed. True when the repeat goes on.
bool still_running(Repeat& x) {
  const MethodFault& f = x.method->fault();
  if (!f) return true;
  if (f.kind == MethodFault::Kind::kStopped)
    x.r.stopped = true;
  else
    x.r.fault = f;
  return false;
}

}  // namespace

std::vector<RunResult> run_learning_group(const Config& cfg, std::span<const int> repeats,
                                          std::atomic<std::int64_t>* episodes_done, const std::atomic<bool>* stop,
                                          const MethodLog* log) {
  const std::uint64_t root = cfg.protocol.seed;
  const auto plant = make_plant(cfg);
  const ParamLayout layout = param_layout(cfg, *plant);
  std::vector<Repeat> group(repeats.size());
  bool record = false;
  for (std::size_t g = 0; g < repeats.size(); ++g) {
    Repeat& x = group[g];
    const auto rep = static_cast<std::uint64_t>(repeats[g]);
    x.method = make_method(cfg, layout);
    MethodEnv env;
    env.repeat = repeats[g];
    env.stop = stop;
    if (log && *log) env.log = [log, repeat = repeats[g]](const std::string& line) { (*log)(repeat, line); };
    x.method->attach(env);
    x.r.repeat = repeats[g];
    x.r.seed = repeat_seed(root, rep);
    // initial controller (and sigma, when it is learned)
    Rng init_rng(derive_seed(root, {rep, kStreamInit}));
    const Vec params0 = layout.params(draw_initial_gains(cfg, *plant, layout, init_rng), cfg.policy.sigma);
    x.r.initial_params = params0;
    x.method->reset(params0, derive_seed(root, {rep, kStreamMethod}));
    x.test = make_test_set(cfg.protocol, *plant, rep);
    x.per_update = x.method->episodes();
    if (!still_running(x)) continue;
    // recorded for all when one needs it: a trajectory's outcome does not depend on recording
    record = record || x.method->needs_trajectories();
  }

  // the repeats step together: one rollout holds the episodes of every repeat that trains (or
  // is tested) at this point. Lanes never interact, so each repeat's result is the one it gets
  // alone (tests/test_learn.cpp checks this bit for bit).
  std::vector<EpisodeSpec> specs;
  std::vector<std::size_t> first;  // where each active repeat's episodes start in specs
  std::vector<Repeat*> active;
  std::vector<Trajectory> batch;
  for (int point : evaluation_points(cfg.protocol)) {
    if (stop && stop->load(std::memory_order_relaxed)) {
      for (auto& x : group)
        if (!x.r.failed()) x.r.stopped = true;
      break;
    }
    // every update whose episodes end at or before this evaluation point; a stop request is
    // honoured between updates too, so that one long interval does not delay it (a stopped run
    // is never a result, so where it stops changes no number)
    bool stopping = false;
    for (;;) {
      if (stop && stop->load(std::memory_order_relaxed)) {
        stopping = true;
        break;
      }
      active.clear();
      specs.clear();
      first.clear();
      const auto asks = [&](const Repeat& x) {
        return !x.out() && !x.r.diverged && static_cast<std::int64_t>(x.used) + x.per_update <= point;
      };
      for (auto& x : group)
        if (asks(x)) x.method->prepare_ask();
      for (auto& x : group) {
        if (!asks(x)) continue;
        const EpisodeSource source(*plant, root, static_cast<std::uint64_t>(x.r.repeat),
                                   static_cast<std::uint64_t>(x.update));
        auto mine = x.method->ask(source);
        if (!still_running(x)) continue;
        active.push_back(&x);
        first.push_back(specs.size());
        specs.insert(specs.end(), std::make_move_iterator(mine.begin()), std::make_move_iterator(mine.end()));
      }
      if (active.empty()) break;
      first.push_back(specs.size());
      rollout(*plant, specs, cfg.protocol.train_steps, record, batch);
      for (std::size_t a = 0; a < active.size(); ++a) {
        Repeat& x = *active[a];
        const std::size_t lo = first[a], len = first[a + 1] - first[a];
        const bool finite = x.method->tell(std::span<const EpisodeSpec>(specs).subspan(lo, len),
                                           std::span<const Trajectory>(batch).subspan(lo, len));
        x.used += x.per_update;
        ++x.update;
        if (episodes_done) episodes_done->fetch_add(x.per_update, std::memory_order_relaxed);
        if (!still_running(x)) continue;
        if (!finite) {
          x.r.diverged = true;
          x.r.diverged_at_episode = x.used;
        }
      }
    }
    if (stopping) {
      for (auto& x : group)
        if (!x.r.failed()) x.r.stopped = true;
      break;
    }
    // the test of every repeat whose controller changed, in one rollout
    active.clear();
    specs.clear();
    first.clear();
    for (auto& x : group)
      if (!x.out() && !x.r.diverged) x.method->prepare_test_point(point);
    for (auto& x : group) {
      if (x.out()) continue;
      // the incumbent of a method that names one now (an external program); a diverged run's
      // controller is kept
      if (!x.r.diverged) {
        x.method->at_test_point(point);
        if (!still_running(x)) continue;
      }
      // a non-finite controller counts as failing at the first step of every test episode
      double cost = plant->worst_return(cfg.protocol.test_steps);
      if (x.method->current().allFinite() && x.method->offset().allFinite()) {
        const Vec gains = layout.gains_of(x.method->current());
        const Vec offset = x.method->offset();
        if (x.have_last && bitwise_equal(gains, x.last_gains) && bitwise_equal(offset, x.last_offset)) {
          cost = x.last_cost;
        } else {
          active.push_back(&x);
          first.push_back(specs.size());
          auto mine = test_specs(gains, x.test.starts, x.test.noise_seeds, offset);
          specs.insert(specs.end(), std::make_move_iterator(mine.begin()), std::make_move_iterator(mine.end()));
          x.have_last = true;
          x.last_gains = gains;
          x.last_offset = offset;
        }
      }
      x.r.eval_episodes.push_back(point);
      x.r.eval_costs.push_back(cost);
    }
    if (!active.empty()) {
      first.push_back(specs.size());
      rollout(*plant, specs, cfg.protocol.test_steps, false, batch);
      for (std::size_t a = 0; a < active.size(); ++a) {
        Repeat& x = *active[a];
        const std::size_t lo = first[a], len = first[a + 1] - first[a];
        x.last_cost = summarize_test(std::span<const Trajectory>(batch).subspan(lo, len)).mean_cost;
        x.r.eval_costs.back() = x.last_cost;
      }
    }
    // a test cost beyond the plant's bound (an LQR's closed loop gone unstable) ends learning
    // as non-finite parameters do: the run is diverged at this point, its controller kept
    for (auto& x : group)
      if (!x.out() && !x.r.diverged && plant->return_diverged(x.r.eval_costs.back(), x.r.eval_costs.front())) {
        x.r.diverged = true;
        x.r.diverged_at_episode = x.used;
      }
  }
  std::vector<RunResult> out;
  out.reserve(group.size());
  for (auto& x : group) {
    if (!x.out()) {  // the method hears the result (an external program then exits)
      x.method->finish(x.used, x.r.eval_costs.back());
      still_running(x);
    }
    if (episodes_done && (x.r.diverged || x.r.failed()))
      episodes_done->fetch_add(cfg.protocol.episodes - x.used, std::memory_order_relaxed);
    x.r.final_params = x.method->current();
    x.r.final_offset = x.method->offset();
    x.r.updates = x.update;
    x.r.episodes_used = x.used;
    out.push_back(std::move(x.r));
  }
  return out;
}

RunResult run_learning(const Config& cfg, int repeat, std::atomic<std::int64_t>* episodes_done,
                       const std::atomic<bool>* stop, const MethodLog* log) {
  const int repeats[] = {repeat};
  return std::move(run_learning_group(cfg, repeats, episodes_done, stop, log).front());
}

}  // namespace pgbench
