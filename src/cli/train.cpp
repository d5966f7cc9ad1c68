// pgbench train: the paper's learning protocol over parallel repeats.
#include "experiment/train.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>

#include "cli/common.hpp"
#include "cli/progress.hpp"
#include "config/load.hpp"
#include "core/error.hpp"
#include "io/results.hpp"
#include "registry/registry.hpp"
#include "runner/signals.hpp"
#include "runner/thread_pool.hpp"

namespace pgbench::cli {
namespace {

struct TrainOptions {
  ConfigOptions config;
  std::string method, update, command, output = "results.json", csv;
  int seeds = 20, episodes = 50000, threads = 0;
  std::uint64_t seed = 1;
  double lr = 0.0, noise = 0.0;
  bool no_clip = false;
};

std::string level_text(const std::optional<int>& e) { return e ? std::to_string(*e) : "-"; }

void run_train(const TrainOptions& o, const CLI::App& sub) {
  const Config cfg = build_config(o.config, [&](Config& c) {
    if (sub.count("--method")) c.estimator.method = o.method;
    if (sub.count("--command")) {
      if (!sub.count("--method")) c.estimator.method = "external";
      set_key(c, "/estimator/external/command", o.command, "--command");
    }
    if (sub.count("--update")) c.updater.name = o.update;
    if (sub.count("--seeds")) c.protocol.repeats = o.seeds;
    if (sub.count("--episodes")) c.protocol.episodes = o.episodes;
    if (sub.count("--seed")) c.protocol.seed = o.seed;
    if (sub.count("--lr")) c.updater.lr = o.lr;
    if (sub.count("--noise")) set_key(c, "/plant/noise_level", o.noise, "--noise");
    if (o.no_clip) set_key(c, "/plant/clip_force", false, "--no-clip");
  });
  if (is_gradient_method(cfg) && sub.count("--lr") && !find_updater(cfg.updater.name).uses_lr)
    spdlog::warn("train: --lr is the learning rate of gd and does not apply to {}; its settings are /updater/{}",
                 cfg.updater.name, cfg.updater.name);
  if (!is_gradient_method(cfg) && (sub.count("--update") || sub.count("--lr")))
    throw UsageError(
        "train: " + cfg.estimator.method + " is " +
        (find_method(cfg.estimator.method).kind == MethodKind::kExternal ? "an external" : "a direct-search") +
        " method and takes no update rule (" + (sub.count("--update") ? "--update" : "--lr") +
        "); its settings are /estimator/" + find_search_method(cfg.estimator.method)->section);
  if (sub.count("--command") && cfg.estimator.method != "external")
    throw UsageError("train: --command is the program of the external method, not of " + cfg.estimator.method +
                     " (leave out --method, or give --method external)");
  check_writable(o.output);
  if (!o.csv.empty()) check_writable(o.csv);
  const int threads = o.threads > 0 ? o.threads : hardware_threads();
  RunContext ctx = make_context(threads);
  record_external(ctx, cfg);

  spdlog::info("train: {}, {} repeat{} x {} episodes on {} thread{}", method_label(cfg), cfg.protocol.repeats,
               cfg.protocol.repeats == 1 ? "" : "s", cfg.protocol.episodes, threads, threads == 1 ? "" : "s");
  Progress progress("train", static_cast<std::size_t>(cfg.protocol.repeats),
                    static_cast<std::int64_t>(cfg.protocol.repeats) * cfg.protocol.episodes);
  // SIGINT/SIGTERM: stop at the next update or evaluation point and write nothing (a partial result
  // would look like a finished one); a second signal quits at once
  const TrainOutput out = train(cfg, threads, &progress, install_stop_handlers());
  progress.finish();
  if (out.runs.empty()) throw Interrupted("train: interrupted; no result written");
  ctx.wall_time_s = progress.elapsed_s();

  std::vector<FailedRepeat> failed;
  for (const auto& r : out.runs)
    if (r.failed()) failed.push_back({"repeat " + std::to_string(r.repeat), r.fault});
  // with some repeats failed, the result is written to be read (each failed run's status is
  // "error", and readers refuse the file); with all of them, there is nothing to read
  if (failed.size() == out.runs.size()) raise_failures("train", failed);
  std::vector<std::pair<std::string, std::string>> outputs{{o.output, dump_json(train_result_json(cfg, out, ctx))}};
  if (!o.csv.empty()) outputs.emplace_back(o.csv, train_curves_csv(cfg, out, method_label(cfg)));
  write_outputs(outputs);  // both or neither
  if (!failed.empty()) {
    spdlog::warn("train: {} of {} repeats failed; {} marks them \"error\" and is no result", failed.size(),
                 out.runs.size(), o.output);
    raise_failures("train", failed);
  }
  int diverged = 0;
  for (const auto& r : out.runs) diverged += r.diverged ? 1 : 0;
  const auto& s = out.summary;
  std::string levels;  // "episodes to -120: 1200, to -80: 3400" (the plant's levels)
  for (const auto& l : s.reached)
    levels += (levels.empty() ? ", episodes to " : ", to ") + l.name + ": " + level_text(l.episode);
  spdlog::info("train: initial {:.1f}, best {:.1f} at episode {}{}{}; {:.1f} s", s.initial, s.best, s.best_episode,
               levels, diverged ? fmt::format(", {} diverged", diverged) : "", ctx.wall_time_s);
}

}  // namespace

void setup_train(CLI::App& sub) {
  auto o = std::make_shared<TrainOptions>();
  sub.add_option("--method", o->method,
                 "method (estimator.method): " + methods_with_kinds() +
                     "; a gradient method takes --update, a direct-search method has its own rule");
  sub.add_option("--update", o->update, "update rule: " + names_or(updater_names()) + " (updater.name)");
  sub.add_option("--command", o->command,
                 "the program of the external method (estimator.external.command; implies --method external), run "
                 "with /bin/sh -c once per repeat; docs/external-methods.md");
  sub.add_option("--seeds", o->seeds, "independent repeats (protocol.repeats, default 20)")
      ->default_str(kPresetDefault);
  sub.add_option("--episodes", o->episodes, "training episodes per repeat (protocol.episodes, default 50000)")
      ->default_str(kPresetDefault);
  sub.add_option("--seed", o->seed, "root seed (protocol.seed, default 1)")->default_str(kPresetDefault);
  sub.add_option("--lr", o->lr, "gd learning rate (updater.lr; default: the paper's rate for the method)")
      ->default_str("the paper's");
  sub.add_option("--noise", o->noise, "plant noise level (plant.noise_level)")->default_str(kPresetDefault);
  sub.add_flag("--no-clip", o->no_clip, "unbounded force (plant.clip_force = false)");
  sub.add_option("--threads", o->threads, "worker threads (0, the default: all cores); results do not depend on it");
  sub.add_option("-o,--output", o->output, "result JSON file, - for stdout (default results.json)");
  sub.add_option("--csv", o->csv, "also write the learning curves as long-format CSV");
  add_config_options(sub, o->config);
  sub.callback([o, &sub] { run_train(*o, sub); });
}

}  // namespace pgbench::cli
