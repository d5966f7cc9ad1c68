// pgbench_bench: throughput of the hot paths, scalar reference against the batched kernel, and
// the wall time of a reference sweep on 1 and 2 threads, with the ratios, all in one run
// (prints, never asserts). Ratios between lines of one run are what to compare; absolute
// numbers depend on the machine and its load. docs/performance.md has the figures.
//   pgbench_bench [--quick] [--sweep FILE]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "config/load.hpp"
#include "experiment/evaluate.hpp"
#include "experiment/learn.hpp"
#include "experiment/rollout.hpp"
#include "experiment/sweep.hpp"
#include "plant/cart_pole.hpp"

using namespace pgbench;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Runs f (one unit of work) until at least min_seconds have passed; returns seconds per unit.
template <class F>
double per_call(F&& f, double min_seconds) {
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
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--sweep") == 0 && i + 1 < argc) sweep_file = argv[++i];
  }
  const double min_s = quick ? 0.1 : 0.5;
  Config cfg;
  PlantConfig scalar_cfg = cfg.plant;
  scalar_cfg.kernel = "scalar";
  const CartPole batched(cfg.plant), scalar(scalar_cfg);
  const Vec4 gains(30.61, 7.77, 0.45, 1.72);
  const TestSet test = make_test_set(cfg.protocol, 0);
  std::printf("episode-steps per second, per core (one thread)\n");

  // 1. the plant kernel alone: 32 lanes x 100 control intervals under a fixed force pattern
  for (std::size_t lanes : {std::size_t{32}, std::size_t{50}}) {
    const int steps = 100;
    BatchState s0(lanes);
    std::vector<double> force(lanes);
    for (std::size_t i = 0; i < lanes; ++i) {
      s0.set(i, test.starts[i % test.starts.size()]);
      force[i] = 0.1 * static_cast<double>(i % 7) - 0.3;
    }
    const double work = static_cast<double>(lanes) * steps;
    const double ts = per_call(
        [&] {
          BatchState s = s0;
          for (int t = 0; t < steps; ++t)
            for (std::size_t i = 0; i < lanes; ++i) s.set(i, cart_pole_interval(cfg.plant, s.get(i), force[i]));
          sink += s.angle[0];
        },
        min_s);
    const double tb = per_call(
        [&] {
          BatchState s = s0;
          for (int t = 0; t < steps; ++t)
            cart_pole_step_lanes(cfg.plant, lanes, s.angle.data(), s.omega.data(), s.pos.data(), s.vel.data(),
                                 force.data());
          sink += s.angle[0];
        },
        min_s);
    char what[64];
    std::snprintf(what, sizeof what, "plant kernel, %zu lanes in lockstep", lanes);
    line(what, work / ts, work / tb);
  }

  // 2. an evaluation: 50 noise-free test episodes x 500 steps (record=false)
  {
    auto eval = [&](const Plant& plant) {
      return [&] { sink += evaluate_controller(plant, gains, test.starts, {}, 500).mean_cost; };
    };
    const double work = 50.0 * 500.0;
    line("evaluation 50x500, stabilising gains", work / per_call(eval(scalar), min_s),
         work / per_call(eval(batched), min_s));
  }

  // 3. a recorded training batch: 10 episodes x 200 steps, stochastic policy
  {
    std::vector<EpisodeSpec> specs(10);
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
    const double work = 10.0 * 200.0;
    line("training batch 10x200, recorded, sigma 1", work / per_call(batch(scalar), min_s),
         work / per_call(batch(batched), min_s));
  }
  std::printf("(checksum %.6g)\n", sink);
  return 0;
}
