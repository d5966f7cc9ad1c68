// pgbench simulate: one episode of a fixed, noise-free controller from a given start state.
#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>
#include <optional>

#include "cli/common.hpp"
#include "config/load.hpp"
#include "core/error.hpp"
#include "core/file_kind.hpp"
#include "experiment/learn.hpp"
#include "io/output.hpp"
#include "registry/registry.hpp"
#include "rollout/rollout.hpp"

namespace pgbench::cli {
namespace {

struct SimulateOptions {
  ConfigOptions config;
  ControllerOptions controller;
  std::string state, format = "csv", output = "-";
  int steps = 500;
  double noise = -1.0;
  std::uint64_t seed = 1;
  bool no_clip = false;
};

void run_simulate(const SimulateOptions& o, const CLI::App& sub) {
  // --from: a learned controller with the config it was learned with, from its repeat's first test start
  ConfigOptions co = o.config;
  const std::optional<LearnedController> learned =
      learned_controller(sub, "simulate", o.controller.from, o.controller.repeat, co);
  const Config cfg = build_config(
      co,
      [&](Config& c) {
        if (sub.count("--steps")) c.protocol.test_steps = o.steps;
        if (sub.count("--noise")) set_key(c, "/plant/noise_level", o.noise, "--noise");
        if (sub.count("--seed")) c.protocol.seed = o.seed;
        if (o.no_clip) set_key(c, "/plant/clip_force", false, "--no-clip");
      },
      Use::kFixedController);
  const auto plant = make_plant(cfg);
  const PlantSpec& ps = plant->spec();
  const ParamLayout layout = param_layout(cfg, *plant);
  const Vec gains = controller_gains(o.controller, learned, layout, cfg.plant.name);
  // without --state: the first start of the test set of repeat 0 (as `evaluate` draws it), or of
  // --from's repeat
  const TestSet test = make_test_set(cfg.protocol, *plant, static_cast<std::uint64_t>(learned ? learned->repeat : 0));
  const State start = o.state.empty() ? test.starts.front() : parse_state(o.state, ps, cfg.plant.name);
  check_writable(o.output);

  EpisodeSpec spec;
  spec.gains = gains;
  if (learned && learned->offset.size() > 0) spec.offset = learned->offset;
  spec.start = start;
  spec.plant_seed = test.noise_seeds.front();
  std::vector<Trajectory> out;
  const auto t0 = std::chrono::steady_clock::now();
  rollout(*plant, std::span(&spec, 1), cfg.protocol.test_steps, true, out);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Trajectory& tr = out.front();

  std::string text;
  if (o.format == "json") {
    Json j = envelope(FileKind::kSimulate);
    // the provenance every result file has (version, commit, host, argv, time)
    RunContext ctx = make_context(1);
    ctx.wall_time_s = secs;
    j["context"] = context_json(ctx);
    j["config"] = echo_json(cfg);
    j["gains"] = std::vector<double>(gains.begin(), gains.end());
    j["total_cost"] = tr.ret;
    j["length"] = tr.length;
    j["failed"] = tr.failed;
    Json cols;
    const auto len = static_cast<std::size_t>(tr.length);
    Json steps = Json::array(), reward = Json::array();
    for (std::size_t t = 0; t <= len; ++t) {
      steps.push_back(t);
      reward.push_back(t == 0 ? Json(nullptr) : Json(tr.rewards[t - 1]));
    }
    cols["step"] = steps;
    for (std::size_t k = 0; k < ps.state_dim(); ++k) {
      Json c = Json::array();
      for (std::size_t t = 0; t <= len; ++t) c.push_back(finite_or_null(tr.state(t)[k]));
      cols[ps.state_names[k]] = c;
    }
    for (std::size_t a = 0; a < ps.action_dim(); ++a) {
      Json c = Json::array();
      for (std::size_t t = 0; t <= len; ++t) c.push_back(t == 0 ? Json(nullptr) : Json(tr.applied(t - 1)[a]));
      cols[ps.action_names[a]] = c;
    }
    cols["reward"] = reward;
    j["columns"] = cols;
    text = dump_json(j);
  } else {
    text = "step," + state_header(ps) + "," + join_names(ps.action_names, ",") + ",reward\n";
    for (std::size_t t = 0; t <= static_cast<std::size_t>(tr.length); ++t) {
      text += std::to_string(t);
      for (std::size_t k = 0; k < ps.state_dim(); ++k) text += "," + format_double(tr.state(t)[k]);
      for (std::size_t a = 0; a < ps.action_dim(); ++a)
        text += t == 0 ? "," : "," + format_double(tr.applied(t - 1)[a]);
      text += t == 0 ? "," : "," + format_double(tr.rewards[t - 1]);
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
  add_controller_options(sub, o->controller,
                         "run repeat --repeat's final controller, with the config it was learned with", "runs");
  sub.add_option("--state", o->state,
                 "start state, one number per state component in `pgbench list` order (default: first test start of "
                 "--seed)");
  sub.add_option("--steps", o->steps, "episode length N (protocol.test_steps, default 500)")
      ->default_str(kPresetDefault);
  sub.add_option("--noise", o->noise, "plant noise level (plant.noise_level)")->default_str(kPresetDefault);
  sub.add_option("--seed", o->seed, "root seed (protocol.seed): default start state and plant noise")
      ->default_str(kPresetDefault);
  sub.add_flag("--no-clip", o->no_clip, "unbounded force (plant.clip_force = false)");
  sub.add_option("--format", o->format, "csv or json")->check(CLI::IsMember({"csv", "json"}));
  sub.add_option("-o,--output", o->output, "output file, - for stdout");
  add_config_options(sub, o->config);
  sub.callback([o, &sub] { run_simulate(*o, sub); });
}

}  // namespace pgbench::cli
