// pgbench merge: the results of a sharded sweep from its job files (docs/cluster.md).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "cli/common.hpp"
#include "cli/progress.hpp"
#include "core/error.hpp"
#include "io/folder.hpp"
#include "runner/thread_pool.hpp"
#include "sweep/sweep.hpp"

namespace pgbench::cli {
namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string output;
  int threads = 0;  // 0: all cores
};

void run_merge(const MergeOptions& o) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  for (const auto& d : o.dirs) {
    std::error_code ec;
    const fs::path c = fs::weakly_canonical(d, ec);
    bool seen = false;
    for (const auto& x : dirs) seen = seen || fs::weakly_canonical(x, ec) == c;
    if (!seen) dirs.emplace_back(d);
  }
  SweepManifest m = read_sweep_manifest(dirs.front());
  for (std::size_t i = 1; i < dirs.size(); ++i) {
    const SweepManifest other = read_sweep_manifest(dirs[i]);
    if (other.hash != m.hash)
      throw ConfigError("merge: " + dirs[i].string() + " holds sweep " + other.hash + ", but " + dirs.front().string() +
                        " holds sweep " + m.hash + " (not shards of one sweep)");
  }
  const fs::path out_dir = o.output.empty() ? dirs.front() : fs::path(o.output);
  std::error_code ec;
  const bool created = !fs::exists(out_dir, ec);
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) throw OutputError("cannot create the output folder " + out_dir.string());
  try {
    const FolderLock lock(out_dir, FolderLock::Mode::kExclusive, "merge");
    FolderFiles(out_dir).check_writable(sweep_output_names(m), "merge");
    LogObserver log;
    const SweepJobFiles files = find_sweep_jobs(m, dirs, &log);
    RunContext ctx = make_context(1);
    ctx.wall_time_s = files.seconds;  // the sum of the jobs' wall times
    ctx.summed_jobs = static_cast<int>(sweep_jobs(m.experiments).size());
    const int threads = o.threads > 0 ? o.threads : hardware_threads();
    write_sweep_outputs(
        out_dir, m,
        [&](std::size_t first, std::size_t count) { return load_sweep_experiments(m, files, first, count, threads); },
        sweep_output_batch(threads), ctx, "merge");
  } catch (...) {
    // a folder this merge created holds nothing of use when it fails: only its lock
    if (created) {
      fs::remove(out_dir / kFolderLockName, ec);
      fs::remove(out_dir, ec);
    }
    throw;
  }
  spdlog::info(
      "merge: sweep {}: {} experiments from {} folder{}; wrote {} result files, index.json, summary.md, summary.csv "
      "and curves.csv.gz to {}",
      m.hash, m.experiments.size(), dirs.size(), dirs.size() == 1 ? "" : "s", m.experiments.size(), out_dir.string());
}

}  // namespace

void setup_merge(CLI::App& sub) {
  auto o = std::make_shared<MergeOptions>();
  sub.add_option("dirs", o->dirs, "output folders of the shards (each holding jobs/sweep.json)")->required();
  sub.add_option("-o,--output", o->output, "where the results go (default: the first folder)");
  sub.add_option("--threads", o->threads,
                 "threads for the statistics (default: all cores); results do not depend on it");
  sub.callback([o] { run_merge(*o); });
}

}  // namespace pgbench::cli
