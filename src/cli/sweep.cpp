// pgbench sweep: many experiments as one job list on the thread pool.
#include "experiment/sweep.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "cli/common.hpp"
#include "core/error.hpp"
#include "io/results.hpp"
#include "runner/progress.hpp"
#include "runner/thread_pool.hpp"

namespace pgbench::cli {
namespace {

struct SweepOptions {
  std::string sweep_file, preset, output = "sweep";
  std::vector<std::string> sets;
  int threads = 0, seeds = 0, episodes = 0;
  std::uint64_t seed = 1;
};

void run_sweep_command(const SweepOptions& o, const CLI::App& sub) {
  std::vector<std::string> plain;
  std::vector<SweepAxis> axes;
  split_sets(o.sets, plain, axes);
  const auto experiments = expand_sweep(o.sweep_file, o.preset, plain, axes, [&](Config& c) {
    if (sub.count("--seeds")) c.protocol.repeats = o.seeds;
    if (sub.count("--episodes")) c.protocol.episodes = o.episodes;
    if (sub.count("--seed")) c.protocol.seed = o.seed;
  });
  std::error_code ec;
  std::filesystem::create_directories(o.output, ec);
  if (ec || !std::filesystem::is_directory(o.output)) throw OutputError("cannot create the output folder " + o.output);
  check_writable((std::filesystem::path(o.output) / "index.json").string());
  for (const auto& e : experiments) {
    // every result file must be writable before hours of work go into it
    if (e.name.find('/') != std::string::npos || e.name.size() > 200)
      throw ConfigError("experiment name \"" + e.name + "\" cannot be a file name (no '/', at most 200 bytes)");
    check_writable((std::filesystem::path(o.output) / (e.name + ".json")).string());
  }

  const int threads = o.threads > 0 ? o.threads : hardware_threads();
  std::size_t jobs = 0;
  std::int64_t episodes = 0;
  for (const auto& e : experiments) {
    jobs += static_cast<std::size_t>(e.config.protocol.repeats);
    episodes += static_cast<std::int64_t>(e.config.protocol.repeats) * e.config.protocol.episodes;
  }
  spdlog::info("sweep: {} experiments, {} jobs on {} threads", experiments.size(), jobs, threads);
  RunContext ctx = make_context(threads);
  Progress progress("sweep", jobs, episodes);
  const auto out = run_sweep(experiments, threads, &progress);
  ctx.wall_time_s = progress.elapsed_s();

  const std::filesystem::path dir(o.output);
  Json index;
  index["context"] = context_json(ctx);
  index["sweep"] = o.sweep_file;
  Json list = Json::array();
  for (std::size_t i = 0; i < experiments.size(); ++i) {
    const std::string file = experiments[i].name + ".json";
    write_output((dir / file).string(), dump_json(train_result_json(experiments[i].config, out[i], ctx)));
    Json e;
    e["name"] = experiments[i].name;
    e["file"] = file;
    e["method"] = experiments[i].config.estimator.method;
    e["updater"] = experiments[i].config.updater.name;
    e["summary"] = summary_json(out[i].summary);
    list.push_back(e);
  }
  index["experiments"] = list;
  write_output((dir / "summary.csv").string(), sweep_summary_csv(experiments, out));
  write_output((dir / "summary.md").string(), sweep_summary_markdown(experiments, out));
  write_output((dir / "index.json").string(), dump_json(index));
  spdlog::info("sweep: wrote {} result files, index.json, summary.md and summary.csv to {} ({:.1f} s)",
               experiments.size(), o.output, ctx.wall_time_s);
}

}  // namespace

void setup_sweep(CLI::App& sub) {
  auto o = std::make_shared<SweepOptions>();
  sub.add_option("sweep", o->sweep_file, "sweep file (JSON: base, set, experiments, axes); see docs/usage.md");
  sub.add_option("--preset", o->preset, "base preset applied before the sweep file's");
  sub.add_option("--set", o->sets, "override for every experiment; k=v1,v2,... adds an axis (repeatable)")
      ->take_all()
      ->expected(1);
  sub.add_option("--seeds", o->seeds, "repeats of every experiment (protocol.repeats)");
  sub.add_option("--episodes", o->episodes, "training episodes of every experiment (protocol.episodes)");
  sub.add_option("--seed", o->seed, "root seed of every experiment (protocol.seed)");
  sub.add_option("--threads", o->threads, "worker threads (default: all cores); results do not depend on it");
  sub.add_option("-o,--output", o->output, "output folder (default ./sweep)");
  sub.callback([o, &sub] { run_sweep_command(*o, sub); });
}

}  // namespace pgbench::cli
