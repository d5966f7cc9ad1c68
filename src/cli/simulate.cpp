// pgbench simulate: one episode of a fixed, noise-free controller from a given start state.
#include <spdlog/spdlog.h>

#include <memory>

#include "cli/common.hpp"
#include "config/load.hpp"
#include "core/error.hpp"
#include "experiment/learn.hpp"
#include "experiment/rollout.hpp"
#include "io/output.hpp"
#include "registry.hpp"

namespace pgbench::cli {
namespace {

struct SimulateOptions {
  ConfigOptions config;
  std::string gains, state, format = "csv", output = "-";
  int steps = 500;
  double noise = -1.0;
  std::uint64_t seed = 1;
  bool no_clip = false;
};

void run_simulate(const SimulateOptions& o, const CLI::App& sub) {
  const Config cfg = build_config(
      o.config,
      [&](Config& c) {
        if (sub.count("--steps")) c.protocol.test_steps = o.steps;
        if (sub.count("--noise")) c.plant.noise_level = o.noise;
        if (sub.count("--seed")) c.protocol.seed = o.seed;
        if (o.no_clip) c.plant.clip_force = false;
      },
      Use::kFixedController);
  const Vec4 gains = parse_gains(o.gains);
  // without --state: the first start of the test set of repeat 0 (as `evaluate` draws it)
  const TestSet test = make_test_set(cfg.protocol, 0);
  const State start = o.state.empty() ? test.starts.front() : parse_four(o.state, "--state");
  check_writable(o.output);

  const auto plant = make_plant(cfg.plant);
  EpisodeSpec spec;
  spec.gains = gains;
  spec.start = start;
  spec.plant_seed = test.noise_seeds.front();
  std::vector<Trajectory> out;
  rollout(*plant, std::span(&spec, 1), cfg.protocol.test_steps, true, out);
  const Trajectory& tr = out.front();

  std::string text;
  if (o.format == "json") {
    Json j;
    j["config"] = to_json(cfg);
    j["gains"] = {gains[0], gains[1], gains[2], gains[3]};
    j["total_cost"] = tr.ret;
    j["length"] = tr.length;
    j["failed"] = tr.failed;
    Json cols;
    const char* names[] = {"angle", "angular_velocity", "position", "velocity"};
    Json steps = Json::array(), force = Json::array(), reward = Json::array();
    for (std::size_t t = 0; t < tr.states.size(); ++t) {
      steps.push_back(t);
      force.push_back(t == 0 ? Json(nullptr) : Json(tr.forces[t - 1]));
      reward.push_back(t == 0 ? Json(nullptr) : Json(tr.rewards[t - 1]));
    }
    cols["step"] = steps;
    for (std::size_t k = 0; k < 4; ++k) {
      Json c = Json::array();
      for (const auto& x : tr.states) c.push_back(finite_or_null(x[k]));
      cols[names[k]] = c;
    }
    cols["force"] = force;
    cols["reward"] = reward;
    j["columns"] = cols;
    text = dump_json(j);
  } else {
    text = "step,angle,angular_velocity,position,velocity,force,reward\n";
    for (std::size_t t = 0; t < tr.states.size(); ++t) {
      const State& x = tr.states[t];
      text += std::to_string(t);
      for (double v : x) text += "," + format_double(v);
      text += t == 0 ? ",," : "," + format_double(tr.forces[t - 1]) + "," + format_double(tr.rewards[t - 1]);
      text += "\n";
    }
  }
  write_output(o.output, text);
  spdlog::info("simulate: {} steps, total cost {}, {}", tr.length, format_double(tr.ret),
               tr.failed ? "failed"
                         : (tr.rewards.empty() || tr.rewards.back() != 0.0 ? "not in the target at the end"
                                                                           : "in the target at the end"));
}

}  // namespace

void setup_simulate(CLI::App& sub) {
  auto o = std::make_shared<SimulateOptions>();
  sub.add_option("--gains", o->gains, "controller gains theta (angle, angular velocity, position, velocity)")
      ->required();
  sub.add_option("--state", o->state,
                 "start state angle,angular_velocity,position,velocity (default: first test start of --seed)");
  sub.add_option("--steps", o->steps, "episode length N (protocol.test_steps, default 500)");
  sub.add_option("--noise", o->noise, "plant noise level (plant.noise_level)");
  sub.add_option("--seed", o->seed, "root seed (protocol.seed): default start state and plant noise");
  sub.add_flag("--no-clip", o->no_clip, "unbounded force (plant.clip_force = false)");
  sub.add_option("--format", o->format, "csv or json")->check(CLI::IsMember({"csv", "json"}));
  sub.add_option("-o,--output", o->output, "output file, - for stdout");
  add_config_options(sub, o->config);
  sub.callback([o, &sub] { run_simulate(*o, sub); });
}

}  // namespace pgbench::cli
