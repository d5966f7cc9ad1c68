#include "experiment/rollout.hpp"

namespace pgbench {

void rollout(const Plant& plant, std::span<const EpisodeSpec> specs, int steps, bool record,
             std::vector<Trajectory>& out) {
  const std::size_t n = specs.size();
  out.assign(n, Trajectory{});
  BatchState s(n);
  std::vector<Rng> explore, noise;
  explore.reserve(n);
  noise.reserve(n);
  std::vector<std::uint8_t> active(n, 1);
  std::vector<double> force(n, 0.0), action(n, 0.0);
  const auto cap = static_cast<std::size_t>(steps);
  for (std::size_t i = 0; i < n; ++i) {
    s.set(i, specs[i].start);
    explore.emplace_back(specs[i].policy_seed);
    noise.emplace_back(specs[i].plant_seed);
    if (record) {
      out[i].states.reserve(cap + 1);
      out[i].actions.reserve(cap);
      out[i].forces.reserve(cap);
      out[i].rewards.reserve(cap);
      out[i].states.push_back(specs[i].start);
    }
  }
  std::size_t running = n;
  for (int t = 0; t < steps && running > 0; ++t) {
    // actions of all running episodes
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      const double mean = policy_mean(specs[i].gains, s.get(i));
      action[i] = specs[i].sigma > 0.0 ? mean + specs[i].sigma * explore[i].normal() : mean;
      force[i] = plant.applied_force(action[i]);
    }
    // one control interval for the whole batch
    plant.step(s, force.data(), active.data(), noise.data());
    // rewards, judged on the state after the step
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      const State x = s.get(i);
      const Region region = plant.judge(x);
      const double r = step_reward(region, t, steps);
      Trajectory& tr = out[i];
      tr.ret += r;
      tr.length = t + 1;
      if (record) {
        tr.states.push_back(x);
        tr.actions.push_back(action[i]);
        tr.forces.push_back(force[i]);
        tr.rewards.push_back(r);
      }
      if (region == Region::kFailed) {
        tr.failed = true;
        active[i] = 0;
        --running;
      }
    }
  }
}

}  // namespace pgbench
