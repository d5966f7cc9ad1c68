// pgbench report: docs-ready Markdown from a sweep's result files.
#include "report/report.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <memory>

#include "cli/common.hpp"
#include "core/error.hpp"
#include "report/beyond.hpp"

extern char** environ;

namespace pgbench::cli {
namespace {

// gnuplot SCRIPT, without a shell (the path needs no quoting), its stderr discarded; true when
// it ran and exited with 0
bool run_gnuplot(const std::string& script) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  std::string prog = "gnuplot", arg = script;
  char* argv[] = {prog.data(), arg.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return false;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

void setup_report(CLI::App& sub) {
  auto o = std::make_shared<ReportOptions>();
  o->paper_file = "docs/paper-numbers.json";
  o->output = "docs/reproduction.md";
  o->figures_dir = "docs/figures";
  o->command = "bash scripts/reproduce.sh";
  auto no_gnuplot = std::make_shared<bool>(false);
  auto beyond = std::make_shared<bool>(false);
  auto tuning = std::make_shared<std::string>();
  auto title = std::make_shared<std::string>();
  auto prefix = std::make_shared<std::string>("beyond");
  auto levels = std::make_shared<std::vector<double>>();
  auto optima = std::make_shared<std::vector<std::string>>();
  sub.add_option("results", o->results_dir, "a sweep's output folder (holding index.json)")->required();
  sub.add_option("--paper", o->paper_file, "the paper's numbers (default docs/paper-numbers.json)");
  sub.add_option("-o,--output", o->output, "Markdown file (default docs/reproduction.md)");
  sub.add_option("--figures", o->figures_dir, "folder for SVG figures with their data and gnuplot scripts");
  sub.add_option("--command", o->command, "the regenerating command quoted in the report");
  sub.add_option("--notes", o->notes_file, "hand-written Markdown appended to the report (the discussion)");
  sub.add_flag("--no-gnuplot", *no_gnuplot, "write data and scripts but do not call gnuplot");
  sub.add_flag("--beyond", *beyond,
               "the 'Beyond the paper' page instead (every method beside the paper's best, rliable's aggregates; "
               "default output docs/beyond.md, figures docs/figures/beyond)");
  sub.add_option("--tuning", *tuning, "with --beyond: the tuning sweep's output folder, shown with the rule's pick");
  sub.add_option("--title", *title, "with --beyond: the page's title (default: the cart-pole's)");
  sub.add_option("--level", *levels,
                 "with --beyond: a test cost whose first crossing the tables give (repeatable; default -120 and -80)");
  sub.add_option("--figure-prefix", *prefix,
                 "with --beyond: figure file names PREFIX-profile.svg, ... (default beyond)");
  sub.add_option("--optimum", *optima,
                 "a `pgbench optimum` result for the same plant, initial controllers and test: adds each method's "
                 "optimality gap, paired by repeat (repeatable)");
  sub.callback([o, no_gnuplot, beyond, tuning, title, prefix, levels, optima, &sub] {
    if (!*no_gnuplot) o->render = run_gnuplot;
    if (*beyond) {
      BeyondOptions b;
      b.results_dir = o->results_dir;
      b.tuning_dir = *tuning;
      b.output = sub.count("--output") ? o->output : "docs/beyond.md";
      b.figures_dir = sub.count("--figures") ? o->figures_dir : "docs/figures/beyond";
      b.command = sub.count("--command") ? o->command : "bash scripts/beyond.sh";
      b.render = o->render;
      b.notes_file = o->notes_file;
      b.title = *title;
      b.figure_prefix = *prefix;
      if (!levels->empty()) b.levels = *levels;
      b.optima = *optima;
      const int figures = write_beyond_report(b);
      spdlog::info("report: wrote {} with {} figures in {}", b.output, figures, b.figures_dir);
      return;
    }
    for (const char* flag : {"--tuning", "--title", "--level", "--figure-prefix"})
      if (sub.count(flag)) throw pgbench::UsageError(std::string(flag) + " needs --beyond");
    o->optima = *optima;
    const int figures = write_report(*o);
    spdlog::info("report: wrote {} with {} figures in {}", o->output, figures, o->figures_dir);
  });
}

}  // namespace pgbench::cli
