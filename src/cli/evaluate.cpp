// pgbench evaluate: the paper's test protocol for a fixed controller.
#include "experiment/evaluate.hpp"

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
#include "stats/stats.hpp"

namespace pgbench::cli {
namespace {

struct EvaluateOptions {
  ConfigOptions config;
  ControllerOptions controller;
  std::string offset, starts_file, format = "json", output = "-";
  int episodes = 50, steps = 500;
  double noise = 0.0;
  std::uint64_t seed = 1;
  bool no_clip = false;
};

void run_evaluate(const EvaluateOptions& o, const CLI::App& sub) {
  // --from: a learned controller with the config it was learned with, tested on its repeat's test set
  ConfigOptions co = o.config;
  const std::optional<LearnedController> learned =
      learned_controller(sub, "evaluate", o.controller.from, o.controller.repeat, co);
  const Config cfg = build_config(
      co,
      [&](Config& c) {
        if (sub.count("--episodes")) c.protocol.test_episodes = o.episodes;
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
  Vec offset;
  if (learned) {
    offset = learned->offset;
  } else if (sub.count("--offset")) {
    const auto u0 = parse_numbers(o.offset, "--offset", ps.action_dim(), "one per action component");
    offset = Eigen::Map<const Vec>(u0.data(), static_cast<Eigen::Index>(u0.size()));
  }
  TestSet test = make_test_set(cfg.protocol, *plant, static_cast<std::uint64_t>(learned ? learned->repeat : 0));
  if (!o.starts_file.empty()) {
    test.starts = read_starts_csv(o.starts_file, ps);
    if (sub.count("--episodes") && static_cast<std::size_t>(o.episodes) != test.starts.size())
      throw UsageError("evaluate: --episodes " + std::to_string(o.episodes) + " with --starts " + o.starts_file +
                       ", whose " + std::to_string(test.starts.size()) +
                       " rows are the episodes; drop --episodes, or give a file of that many rows");
    test.noise_seeds.clear();
    for (std::size_t i = 0; i < test.starts.size(); ++i)
      test.noise_seeds.push_back(derive_seed(cfg.protocol.seed, {0, kStreamTestNoise, i}));
  }
  check_writable(o.output);

  const auto t0 = std::chrono::steady_clock::now();
  const EvalResult r =
      evaluate_controller(*plant, gains, test.starts, test.noise_seeds, cfg.protocol.test_steps, offset);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::string text;
  if (o.format == "csv") {
    text = "episode," + state_header(ps) + ",cost,length,failed\n";
    for (std::size_t i = 0; i < r.costs.size(); ++i) {
      text += std::to_string(i);
      for (double v : test.starts[i]) text += "," + format_double(v);
      text += "," + format_double(r.costs[i]) + "," + std::to_string(r.lengths[i]) + "," +
              (r.failed[i] ? "true" : "false") + "\n";
    }
  } else {
    Json j = envelope(FileKind::kEvaluate);
    RunContext ctx = make_context(1);
    ctx.wall_time_s = secs;
    j["context"] = context_json(ctx);
    j["config"] = echo_json(cfg);
    j["gains"] = std::vector<double>(gains.begin(), gains.end());
    if (offset.size() > 0) j["offset"] = std::vector<double>(offset.begin(), offset.end());
    j["mean_cost"] = r.mean_cost;
    // the exact expected cost where the plant knows it (the LQR), for an unbounded linear policy
    if (const auto exact = plant->exact_return(gains.data(), cfg.protocol.test_steps); exact && offset.size() == 0)
      j["exact_cost"] = *exact;
    j["std_cost"] = stddev(r.costs);
    j["failures"] = r.failures;
    j["costs"] = r.costs;
    j["lengths"] = r.lengths;
    Json starts = Json::array();
    for (const auto& s : test.starts) starts.push_back(s);
    j["starts"] = starts;
    text = dump_json(j);
  }
  write_output(o.output, text);
  spdlog::info("evaluate: mean cost {:.2f} over {} episodes of {} steps ({} failed), {:.3f} s", r.mean_cost,
               r.costs.size(), cfg.protocol.test_steps, r.failures, secs);
}

}  // namespace

void setup_evaluate(CLI::App& sub) {
  auto o = std::make_shared<EvaluateOptions>();
  add_controller_options(
      sub, o->controller,
      "test repeat --repeat's final controller on that repeat's test set, with the config it was learned with",
      "is tested");
  sub.add_option("--offset", o->offset,
                 "constant action term u0 of an affine controller u = K x + u0, one per action component (ARS V2's "
                 "final_offset)");
  sub.add_option("--episodes", o->episodes, "test episodes M (protocol.test_episodes, default 50)")
      ->default_str(kPresetDefault);
  sub.add_option("--steps", o->steps, "steps per episode N (protocol.test_steps, default 500)")
      ->default_str(kPresetDefault);
  sub.add_option("--seed", o->seed, "root seed of the test set (protocol.seed; repeat 0's test set of train)")
      ->default_str(kPresetDefault);
  sub.add_option("--starts", o->starts_file,
                 "CSV of start states: a header of the plant's state names, comma-separated, in `pgbench list` order");
  sub.add_option("--noise", o->noise, "plant noise level (plant.noise_level)")->default_str(kPresetDefault);
  sub.add_flag("--no-clip", o->no_clip, "unbounded force (plant.clip_force = false)");
  sub.add_option("--format", o->format, "json or csv")->check(CLI::IsMember({"json", "csv"}));
  sub.add_option("-o,--output", o->output, "output file, - for stdout");
  add_config_options(sub, o->config);
  sub.callback([o, &sub] { run_evaluate(*o, sub); });
}

}  // namespace pgbench::cli
