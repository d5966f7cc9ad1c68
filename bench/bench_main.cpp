// pgbench_bench: throughput of the hot paths, scalar reference against the batched kernel, and
// the wall time of a reference sweep on 1 and 2 threads, with the ratios, all in one run
// (prints, never asserts). Ratios between lines of one run are what to compare; absolute
// numbers depend on the machine and its load. docs/performance.md has the figures.
//   pgbench_bench [--quick] [--sweep FILE] [--set key=value]...
// The reference sweep is FILE (default presets/ci-sweep.json) with the --set overrides (default
// protocol.repeats=4 and protocol.episodes=2000: 36 jobs), run with the batched kernel on 1 and 2
// threads and with the scalar kernel on 1 thread.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "config/core_config.hpp"
#include "config/load.hpp"
#include "core/simd.hpp"
#include "experiment/evaluate.hpp"
#include "experiment/learn.hpp"
#include "plant/cart_pole.hpp"
#include "rollout/rollout.hpp"
#include "sweep/sweep.hpp"

using namespace pgbench;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Seconds per call of a and of b: the best of `rounds` rounds, each at least min_seconds per
// side, alternating a and b, so that both see the same load of a shared machine.
template <class A, class B>
std::pair<double, double> per_call(A&& a, B&& b, double min_seconds, int rounds = 5) {
  auto one = [&](auto&& f) {
    f();  // warm-up
    int calls = 0;
    const double t0 = now();
    double t = t0;
    while (t - t0 < min_seconds) {
      f();
      ++calls;
      t = now();
    }
    return (t - t0) / calls;
  };
  double best_a = 1e300, best_b = 1e300;
  for (int r = 0; r < rounds; ++r) {
    best_a = std::min(best_a, one(a));
    best_b = std::min(best_b, one(b));
  }
  return {best_a, best_b};
}

double sink = 0.0;

void line(const char* what, double scalar_rate, double batched_rate) {
  std::printf("%-44s scalar %8.2f M/s (%6.1f ns)  batched %8.2f M/s (%6.2f ns)  ratio %5.1fx\n", what,
              scalar_rate / 1e6, 1e9 / scalar_rate, batched_rate / 1e6, 1e9 / batched_rate, batched_rate / scalar_rate);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string sweep_file = std::string(PGBENCH_SOURCE_DIR) + "/presets/ci-sweep.json";
  std::vector<std::string> sets;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--sweep") == 0 && i + 1 < argc) sweep_file = argv[++i];
    if (std::strcmp(argv[i], "--set") == 0 && i + 1 < argc) sets.emplace_back(argv[++i]);
  }
  if (sets.empty()) sets = {"protocol.repeats=4", "protocol.episodes=2000"};
  spdlog::set_level(spdlog::level::warn);  // no per-experiment log lines from the sweeps
  const double min_s = quick ? 0.05 : 0.2;
  // the kernel's own speed: the early exit off (its own line below)
  CartPoleConfig plant_cfg;
  plant_cfg.early_exit = false;
  CartPoleConfig scalar_cfg = plant_cfg, exiting_cfg = plant_cfg;
  scalar_cfg.kernel = "scalar";
  exiting_cfg.early_exit = true;
  const CartPole batched(plant_cfg), scalar(scalar_cfg), exiting(exiting_cfg);
  const Config cfg;
  const Vec gains = (Vec(4) << 30.61, 7.77, 0.45, 1.72).finished();
  const TestSet test = make_test_set(cfg.protocol, batched, 0);
  std::printf("episode-steps per second, per core (one thread); best of 5 alternating rounds; code path %s\n",
              simd_code_path());

  // 1. the plant kernel alone, under a fixed force pattern. In the operating range (the plant as
  // pgbench uses it: episodes end once |angle| > 0.7) the lanes restart from the test starts
  // every 10 intervals, so every angle stays below 0.3 rad. The falling pole (100 intervals
  // without a restart) swings far past pi/4, where the batched kernel redoes lanes with the
  // reduced sin/cos: a worst case that learning never meets.
  struct KernelCase {
    std::size_t lanes;
    int restart_every;
    const char* what;
  };
  for (const KernelCase kc : {KernelCase{8, 10, "plant kernel, 8 lanes, operating range"},
                              KernelCase{16, 10, "plant kernel, 16 lanes, operating range"},
                              KernelCase{32, 10, "plant kernel, 32 lanes, operating range"},
                              KernelCase{50, 10, "plant kernel, 50 lanes, operating range"},
                              KernelCase{32, 100, "plant kernel, 32 lanes, falling pole"}}) {
    const std::size_t lanes = kc.lanes;
    const int steps = 100;
    BatchState s0(4, lanes);
    std::vector<double> force(lanes);
    for (std::size_t i = 0; i < lanes; ++i) {
      s0.set(i, test.starts[i % test.starts.size()]);
      force[i] = 0.1 * static_cast<double>(i % 7) - 0.3;
    }
    const double work = static_cast<double>(lanes) * steps;
    const auto [ts, tb] = per_call(
        [&] {
          BatchState s = s0;
          for (int t = 0; t < steps; ++t) {
            if (t % kc.restart_every == 0) s = s0;
            for (std::size_t i = 0; i < lanes; ++i) {
              const CartPoleState y = cart_pole_interval(
                  plant_cfg, CartPoleState{s.comp(0)[i], s.comp(1)[i], s.comp(2)[i], s.comp(3)[i]}, force[i]);
              for (std::size_t k = 0; k < 4; ++k) s.comp(k)[i] = y[k];
            }
            sink += s.comp(0)[0];
          }
        },
        [&] {
          BatchState s = s0;
          for (int t = 0; t < steps; ++t) {
            if (t % kc.restart_every == 0) s = s0;
            cart_pole_step_lanes(plant_cfg, lanes, s.comp(0), s.comp(1), s.comp(2), s.comp(3), force.data());
            sink += s.comp(0)[0];
          }
        },
        min_s);
    line(kc.what, work / ts, work / tb);
  }

  // 2. an evaluation: 50 noise-free test episodes x 500 steps (record=false); and 200, the test
  // of a group of 4 repeats as learning runs it
  for (const std::size_t copies : {std::size_t{1}, std::size_t{4}}) {
    std::vector<State> starts;
    for (std::size_t c = 0; c < copies; ++c) starts.insert(starts.end(), test.starts.begin(), test.starts.end());
    auto eval = [&](const Plant& plant) {
      return [&] { sink += evaluate_controller(plant, gains, starts, {}, 500).mean_cost; };
    };
    const double work = static_cast<double>(starts.size()) * 500.0;
    const auto [ts, tb] = per_call(eval(scalar), eval(batched), min_s);
    line(copies == 1 ? "evaluation 50x500, stabilising gains" : "evaluation 200x500 (4 repeats' tests)", work / ts,
         work / tb);
  }
  // the same evaluation of a learned controller, with the early exit of settled episodes (its
  // steps counted as the episodes' full length, simulated or not)
  {
    const Vec learned = (Vec(4) << 66.38, 17.2, 10.0, 11.11).finished();
    auto eval = [&](const Plant& plant) {
      return [&] { sink += evaluate_controller(plant, learned, test.starts, {}, 500).mean_cost; };
    };
    const double work = static_cast<double>(test.starts.size()) * 500.0;
    const auto [ts, tb] = per_call(eval(scalar), eval(exiting), min_s);
    line("evaluation 50x500, learned gains, early exit", work / ts, work / tb);
  }

  // 3. a recorded training batch: 10 episodes x 200 steps, stochastic policy; and 40, the batch
  // of a group of 4 repeats as learning runs it
  for (const std::size_t episodes : {std::size_t{10}, std::size_t{40}}) {
    std::vector<EpisodeSpec> specs(episodes);
    for (std::size_t j = 0; j < specs.size(); ++j) {
      specs[j].gains = gains;
      specs[j].sigma = 1.0;
      specs[j].start = test.starts[j];
      specs[j].policy_seed = j;
    }
    std::vector<Trajectory> out;
    auto batch = [&](const Plant& plant) {
      return [&] {
        rollout(plant, specs, 200, true, out);
        sink += out[0].ret;
      };
    };
    const double work = static_cast<double>(episodes) * 200.0;
    const auto [ts, tb] = per_call(batch(scalar), batch(batched), min_s);
    line(episodes == 10 ? "training batch 10x200, recorded, sigma 1" : "training batch 40x200 (4 repeats' batches)",
         work / ts, work / tb);
  }
  // 4. the reference sweep: wall time on 1 and 2 threads (batched) and on 1 thread (scalar)
  {
    auto sweep = [&](const std::string& kernel) {
      std::vector<std::string> all = sets;
      all.push_back("plant.kernel=" + kernel);
      std::vector<std::string> plain;
      std::vector<SweepAxis> axes;
      split_sets(all, plain, axes);
      return expand_sweep(sweep_file, "", plain, axes, [](Config&) {});
    };
    const auto fast = sweep("batched"), slow = sweep("scalar");
    std::size_t jobs = 0;
    for (const auto& e : fast) jobs += static_cast<std::size_t>(e.config.protocol.repeats);
    // best of `rounds` alternating runs on 1 and 2 threads; the scalar sweep once
    // and, on 1 thread, every repeat alone against repeats in groups (the default)
    const int rounds = quick ? 1 : 3;
    std::string summary1, summary2, summary_alone, summary_scalar;
    double t1 = 1e300, t2 = 1e300, t_alone = 1e300;
    for (int r = 0; r < rounds; ++r) {
      double t0 = now();
      summary1 = sweep_summary_csv(fast, digests_of(run_sweep_in_memory(fast, 1)));
      t1 = std::min(t1, now() - t0);
      t0 = now();
      summary2 = sweep_summary_csv(fast, digests_of(run_sweep_in_memory(fast, 2)));
      t2 = std::min(t2, now() - t0);
      t0 = now();
      summary_alone = sweep_summary_csv(fast, digests_of(run_sweep_in_memory(fast, 1, 1)));
      t_alone = std::min(t_alone, now() - t0);
    }
    const double t0 = now();
    summary_scalar = sweep_summary_csv(slow, digests_of(run_sweep_in_memory(slow, 1)));
    const double t_scalar = now() - t0;
    std::printf("reference sweep %s (%zu experiments, %zu jobs):\n", sweep_file.c_str(), fast.size(), jobs);
    std::printf("  batched, 1 thread  %8.3f s   (repeats in groups of %zu)\n", t1, kRepeatsPerGroup);
    std::printf("  batched, 1 thread  %8.3f s   every repeat alone: groups are %.2fx faster   same results: %s\n",
                t_alone, t_alone / t1, summary1 == summary_alone ? "yes" : "NO");
    std::printf("  batched, 2 threads %8.3f s   speed-up 1 -> 2 threads %.2fx   same results: %s\n", t2, t1 / t2,
                summary1 == summary2 ? "yes" : "NO");
    std::printf("  scalar,  1 thread  %8.3f s   batched is %.2fx faster   same summary: %s\n", t_scalar, t_scalar / t1,
                summary1 == summary_scalar ? "yes" : "no (see docs/performance.md)");
  }
  std::printf("(checksum %.6g)\n", sink);
  return 0;
}
