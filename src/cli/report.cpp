// pgbench report: docs-ready Markdown from a sweep's result files.
#include "io/report.hpp"

#include <spdlog/spdlog.h>

#include <memory>

#include "cli/common.hpp"

namespace pgbench::cli {

void setup_report(CLI::App& sub) {
  auto o = std::make_shared<ReportOptions>();
  o->paper_file = "docs/paper-numbers.json";
  o->output = "docs/reproduction.md";
  o->figures_dir = "docs/figures";
  o->command = "bash scripts/reproduce.sh";
  auto no_gnuplot = std::make_shared<bool>(false);
  sub.add_option("results", o->results_dir, "a sweep's output folder (holding index.json)")->required();
  sub.add_option("--paper", o->paper_file, "the paper's numbers (default docs/paper-numbers.json)");
  sub.add_option("-o,--output", o->output, "Markdown file (default docs/reproduction.md)");
  sub.add_option("--figures", o->figures_dir, "folder for SVG figures with their data and gnuplot scripts");
  sub.add_option("--command", o->command, "the regenerating command quoted in the report");
  sub.add_option("--notes", o->notes_file, "hand-written Markdown appended to the report (the discussion)");
  sub.add_flag("--no-gnuplot", *no_gnuplot, "write data and scripts but do not call gnuplot");
  sub.callback([o, no_gnuplot] {
    o->use_gnuplot = !*no_gnuplot;
    const int figures = write_report(*o);
    spdlog::info("report: wrote {} with {} figures in {}", o->output, figures, o->figures_dir);
  });
}

}  // namespace pgbench::cli
