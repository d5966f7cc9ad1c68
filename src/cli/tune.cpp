// pgbench tune: every method tuned on the same number of configurations, grids extended at an
// edge (sweep/tune.hpp); the rounds are sweeps into one folder, so a tuning resumes where it
// stopped and `pgbench report --beyond --tuning DIR` reads it.
#include "sweep/tune.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "cli/common.hpp"
#include "cli/sweep_run.hpp"
#include "core/error.hpp"
#include "io/folder.hpp"
#include "io/output.hpp"
#include "runner/thread_pool.hpp"

namespace pgbench::cli {
namespace {

constexpr const char* kSweepName = "tune-sweep.json";  // the generated sweep file of the last round
constexpr const char* kPicksName = kTunePicksName;

struct TuneOptions {
  std::string spec, output = "tune";
  int threads = 0;
  bool force = false;
};

std::string values_text(const TuneMethod& m, const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + m.keys[i].key + " = " + format_double(v[i]);
  return s;
}

void run_tune_command(const TuneOptions& o) {
  TuneSpec spec = read_tune_spec(o.spec);
  const std::filesystem::path dir(o.output);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) throw OutputError("cannot create the output folder " + o.output);
  const FolderLock lock(dir, FolderLock::Mode::kExclusive, "tune");
  FolderFiles(dir).check_writable({kSweepName, kPicksName}, "tune");
  const int threads = o.threads > 0 ? o.threads : hardware_threads();
  const std::string sweep_path = (dir / kSweepName).string();
  std::vector<TunePick> picks;
  for (int round = 1;; ++round) {
    SweepManifest m;
    m.sweep = sweep_path;
    m.experiments = expand_tune(spec, sweep_path);
    // the round's sweep file, for the record: `pgbench sweep` of it runs the same experiments
    FolderFiles(dir).write({{kSweepName, dump_json(tune_sweep_json(spec))}}, "tune");
    m.hash = sweep_definition_hash(m.experiments);
    spdlog::info("tune: round {}: {} configurations", round, m.experiments.size());
    WholeSweepOptions w;
    w.threads = threads;
    w.replace_other = o.force;
    w.own_sweep = sweep_path;
    w.lock = false;  // held for the whole tuning
    w.command = "tune";
    RunContext ctx = make_context(threads);
    for (const auto& e : m.experiments) record_external(ctx, e.config);
    const auto out = run_whole_sweep(m, dir, ctx, w);
    picks.clear();
    bool extended = false;
    for (auto& method : spec.methods) {
      picks.push_back(pick_of(method, m.experiments, out));
      const auto valid = [&spec](const TuneMethod& tm) { return method_grid_valid(spec, tm); };
      if (extend_grids(method, picks.back(), spec.max_extensions, valid)) {
        extended = true;
        spdlog::info("tune: {}: the pick ({}) is at an edge of its grid: one more step", method.name,
                     values_text(method, picks.back().values));
      }
    }
    if (!extended) break;
  }
  const TunePicks result = tune_picks(spec, picks);
  FolderFiles(dir).write({{kPicksName, dump_json(to_json(result))}}, "tune");
  // the picks, one line per method, to stdout
  std::string text;
  for (const auto& m : result.methods) {
    text += m.name + "\t" + m.pick.experiment + "\tIQM final " + format_double(m.pick.iqm_final) + "\t" +
            std::to_string(m.pick.diverged) + " diverged\t" + std::to_string(m.configurations) + " configurations";
    for (const auto& k : m.keys)
      if (k.edge != KeyEdge::kInterior) text += "\t" + k.key + ": at its " + key_edge_name(k.edge);
    text += "\n";
  }
  write_output("-", text);
  spdlog::info("tune: wrote {} and the sweep's results to {}", (dir / kPicksName).string(), o.output);
}

}  // namespace

void setup_tune(CLI::App& sub) {
  auto o = std::make_shared<TuneOptions>();
  sub.add_option("spec", o->spec,
                 "tune file (JSON: configurations, set, methods with preset and keys); see "
                 "docs/usage.md#tuning")
      ->required();
  sub.add_option("--threads", o->threads, "worker threads (0, the default: all cores); results do not depend on it");
  sub.add_option("-o,--output", o->output, "output folder (default ./tune): the sweep's results and picks.json");
  sub.add_flag("--force", o->force,
               "the output folder may hold another sweep: remove that sweep's files (as sweep --force)");
  sub.callback([o] { run_tune_command(*o); });
}

}  // namespace pgbench::cli
