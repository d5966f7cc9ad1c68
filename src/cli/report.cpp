// pgbench report: docs-ready Markdown from a sweep's result files.
#include "report/report.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>

#include "cli/common.hpp"
#include "core/error.hpp"
#include "core/input.hpp"
#include "io/folder.hpp"
#include "io/jobfile.hpp"
#include "io/sweep_index.hpp"
#include "report/beyond.hpp"

extern char** environ;

namespace pgbench::cli {
namespace {
namespace fs = std::filesystem;

// The path of `p` inside `dir`, relative to it, or "" when it is outside.
std::string inside(const fs::path& dir, const fs::path& p) {
  std::error_code ec;
  const fs::path rel = fs::weakly_canonical(p, ec).lexically_relative(fs::weakly_canonical(dir, ec));
  if (ec || rel.empty() || *rel.begin() == "..") return "";
  return rel.string();
}

// The hashes of the regular files below `dir` (relative to `base`).
std::map<std::string, std::string> snapshot(const fs::path& base, const fs::path& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) out[it->path().lexically_relative(base).string()] = file_hash(it->path());
  return out;
}

// Runs the report `write` with the sweep folder locked (no sweep or merge writes it meanwhile):
// a report.md inside the folder may replace only pgbench's own, and what the report writes
// there (its Markdown and figures) is listed in the folder's manifest.
int in_results_folder(const std::string& results, const std::string& output, const std::string& figures,
                      const std::function<int()>& write) {
  const fs::path dir(results);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) read_sweep_index(dir);  // the reader names the problem (exit 66)
  const FolderLock lock(dir, FolderLock::Mode::kExclusive, "report");
  FolderFiles folder(dir);
  const std::string md = inside(dir, output);
  if (!md.empty()) folder.check_writable({md}, "report");
  const std::string fig = inside(dir, figures);
  const auto before = fig.empty() ? std::map<std::string, std::string>{} : snapshot(dir, dir / fig);
  const int n = write();
  std::vector<std::string> written;
  if (!md.empty()) written.push_back(md);
  if (!fig.empty())
    for (const auto& [rel, hash] : snapshot(dir, dir / fig)) {
      const auto it = before.find(rel);
      if (it == before.end() || it->second != hash || folder.ours(rel)) written.push_back(rel);
    }
  folder.record(written);
  return n;
}

// Runs gnuplot on the report's scripts, each in its own folder (`cd DIR && gnuplot x.gp`, as a
// user reruns one), without a shell and with its stderr discarded, and counts what did not draw:
// the report says so once, after its last figure.
struct Gnuplot {
  int missing = 0;  // gnuplot could not be started (not installed)
  int failed = 0;   // it ran and exited non-zero
  std::string first_failed;

  bool operator()(const std::string& script) {
    if (missing > 0) return false;  // not installed: no need to look again for every figure
    const fs::path p(script);
    const std::string folder = p.has_parent_path() ? p.parent_path().string() : ".";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
    std::string prog = "gnuplot", arg = p.filename().string();
    char* argv[] = {prog.data(), arg.data(), nullptr};
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
      ++missing;
      return false;
    }
    int status = 0;
    const bool drawn = waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!drawn && failed++ == 0) first_failed = script;
    return drawn;
  }

  // one line for the whole report, or none when every figure was drawn
  void tell(const std::string& figures_dir) const {
    if (missing > 0)
      spdlog::warn(
          "report: gnuplot is not installed (apt-get install gnuplot-nox, or bash scripts/install-deps.sh --report): "
          "no figure drawn; the tables, and each figure's data (.dat) and script (.gp) in {}, are written",
          figures_dir);
    else if (failed > 0)
      spdlog::warn("report: gnuplot failed on {} script{} ({} first); the tables and the data are written", failed,
                   failed == 1 ? "" : "s", first_failed);
  }
};

}  // namespace

void setup_report(CLI::App& sub) {
  auto o = std::make_shared<ReportOptions>();
  auto no_gnuplot = std::make_shared<bool>(false);
  auto beyond = std::make_shared<bool>(false);
  auto tuning = std::make_shared<std::string>();
  auto title = std::make_shared<std::string>();
  auto prefix = std::make_shared<std::string>("beyond");
  auto levels = std::make_shared<std::vector<double>>();
  auto optima = std::make_shared<std::vector<std::string>>();
  sub.add_option(
         "results", o->results_dir,
         "a sweep's output folder (holding index.json), or one train result (RUN.json: RUN-report.md beside it)")
      ->required();
  sub.add_option("--paper", o->paper_file,
                 "the paper's numbers as JSON (default: those compiled in from docs/paper-numbers.json)");
  sub.add_option("-o,--output", o->output,
                 "Markdown file (default RESULTS/report.md, with --beyond RESULTS/beyond.md)");
  sub.add_option("--figures", o->figures_dir,
                 "folder for SVG figures with their data and gnuplot scripts (default RESULTS/figures)");
  sub.add_option("--command", o->command,
                 "the regenerating command quoted in the report (default: `pgbench report RESULTS`)");
  sub.add_option("--notes", o->notes_file,
                 "hand-written Markdown appended to the report (the discussion); with --beyond its {{names}} are "
                 "filled with the page's values");
  auto values = std::make_shared<std::string>();
  sub.add_option("--values", *values, "with --beyond: write every value a --notes file may quote to FILE (JSON)");
  sub.add_flag("--no-gnuplot", *no_gnuplot, "write data and scripts but do not call gnuplot");
  sub.add_flag("--beyond", *beyond,
               "the 'Beyond the paper' page instead (every method beside the paper's best, rliable's aggregates)");
  sub.add_option("--tuning", *tuning, "with --beyond: the tuning sweep's output folder, shown with the rule's pick");
  sub.add_option("--title", *title, "with --beyond: the page's title (default: the cart-pole's)");
  sub.add_option("--level", *levels,
                 "a test return whose first crossing the tables give (repeatable; default: the plant's own levels, "
                 "-120 and -80 on the cart-pole; without --beyond, for the sweep's own experiments)");
  sub.add_option("--figure-prefix", *prefix,
                 "with --beyond: figure file names PREFIX-profile.svg, ... (default beyond)");
  sub.add_option("--optimum", *optima,
                 "a `pgbench optimum` result for the same plant, initial controllers and test: adds each method's "
                 "optimality gap, paired by repeat (repeatable)");
  sub.callback([o, no_gnuplot, beyond, tuning, title, prefix, levels, optima, values, &sub] {
    auto gnuplot = std::make_shared<Gnuplot>();
    if (!*no_gnuplot) o->render = [gnuplot](const std::string& script) { return (*gnuplot)(script); };
    // the report goes next to the sweep unless it is named; a train result's report beside it,
    // named after it (RUN.json: RUN-report.md, figures/RUN-curves.svg)
    std::error_code ec;
    const bool single = fs::is_regular_file(o->results_dir, ec);
    const fs::path given(o->results_dir);
    const fs::path dir = single ? given.parent_path() : given;  // "" for RUN.json: the working folder
    if (!sub.count("--figures")) o->figures_dir = (dir / "figures").string();
    if (*beyond && single)
      throw pgbench::UsageError("--beyond reads a sweep's output folder, not a train result (" + o->results_dir + ")");
    if (*beyond) {
      if (sub.count("--paper")) throw pgbench::UsageError("--paper does not apply with --beyond");
      BeyondOptions b;
      b.results_dir = o->results_dir;
      b.tuning_dir = *tuning;
      b.output = sub.count("--output") ? o->output : (dir / "beyond.md").string();
      b.figures_dir = o->figures_dir;
      b.command = sub.count("--command") ? o->command : "pgbench report " + o->results_dir + " --beyond";
      b.render = o->render;
      b.notes_file = o->notes_file;
      b.values_output = *values;
      b.title = *title;
      b.figure_prefix = *prefix;
      if (!levels->empty()) b.levels = *levels;
      b.optima = *optima;
      const int figures =
          in_results_folder(o->results_dir, b.output, b.figures_dir, [&] { return write_beyond_report(b); });
      gnuplot->tell(b.figures_dir);
      spdlog::info("report: wrote {} with {} figure{} in {}", b.output, figures, figures == 1 ? "" : "s",
                   b.figures_dir);
      return;
    }
    for (const char* flag : {"--tuning", "--title", "--figure-prefix", "--values"})
      if (sub.count(flag)) throw pgbench::UsageError(std::string(flag) + " needs --beyond");
    if (!sub.count("--output"))
      o->output = (dir / (single ? given.stem().string() + "-report.md" : std::string("report.md"))).string();
    o->optima = *optima;
    o->levels = *levels;
    const int figures = in_results_folder(dir.empty() ? "." : dir.string(), o->output, o->figures_dir,
                                          [&] { return write_report(*o); });
    gnuplot->tell(o->figures_dir);
    spdlog::info("report: wrote {} with {} figure{} in {}", o->output, figures, figures == 1 ? "" : "s",
                 o->figures_dir);
  });
}

}  // namespace pgbench::cli
