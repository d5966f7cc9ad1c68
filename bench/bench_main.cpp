// pgbench_bench: throughput figures of the hot paths (prints, never asserts). Ratios between
// lines of one run are what to compare; absolute numbers depend on the machine.
#include <chrono>
#include <cstdio>

#include "config/config.hpp"
#include "experiment/evaluate.hpp"
#include "experiment/learn.hpp"
#include "experiment/rollout.hpp"
#include "plant/cart_pole.hpp"

using namespace pgbench;

template <class F>
double seconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int main() {
  Config cfg;
  const CartPole plant(cfg.plant);
  const Vec4 gains(30.61, 7.77, 0.45, 1.72);
  const TestSet test = make_test_set(cfg.protocol, 0);
  // evaluation: 50 episodes x 500 steps
  const int reps = 200;
  double sink = 0.0;
  const double te = seconds([&] {
    for (int i = 0; i < reps; ++i) sink += evaluate_controller(plant, gains, test.starts, {}, 500).mean_cost;
  });
  std::printf("evaluate 50x500 (noise-free): %.3f ms per evaluation, %.1f M steps/s\n", 1e3 * te / reps,
              reps * 50.0 * 500.0 / te / 1e6);
  // recorded training batch: 10 episodes x 200 steps, stochastic policy
  std::vector<EpisodeSpec> specs(10);
  for (std::size_t j = 0; j < specs.size(); ++j) {
    specs[j].gains = gains;
    specs[j].sigma = 1.0;
    specs[j].start = test.starts[j];
    specs[j].policy_seed = j;
  }
  std::vector<Trajectory> out;
  const double tb = seconds([&] {
    for (int i = 0; i < 5 * reps; ++i) {
      rollout(plant, specs, 200, true, out);
      sink += out[0].ret;
    }
  });
  std::printf("training batch 10x200 (recorded): %.3f ms per batch, %.1f M steps/s\n", 1e3 * tb / (5 * reps),
              5 * reps * 10.0 * 200.0 / tb / 1e6);
  // one full learning repeat at reduced length
  cfg.protocol.episodes = 5000;
  cfg.estimator.method = "vpg";
  const double tl = seconds([&] { sink += run_learning(cfg, 0).eval_costs.back(); });
  std::printf("vpg-rprop repeat, 5000 episodes (101 evaluations): %.3f s\n", tl);
  std::printf("(checksum %.3f)\n", sink);
  return 0;
}
