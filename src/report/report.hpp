#pragma once
// `pgbench report`: turns a sweep's result files into docs-ready Markdown. The sweep's own
// experiments (any that are not the paper's) get a table and learning-curve figures. The
// paper's experiments, found by name, get per paper table our row beside the paper's (numbers
// compiled in from one data file with its source), the paper's learning-curve figures (mean and
// 95% band over repeats) and Figure 2, and the paper's findings checked against our numbers.
// Figures go through gnuplot to SVG, with their data and script files beside them.
#include <functional>
#include <string>
#include <vector>

namespace pgbench {

struct ReportOptions {
  std::string results_dir;  // a sweep's output folder (index.json)
  std::string paper_file;   // the paper's numbers; empty: those compiled in (docs/paper-numbers.json)
  std::string output;       // Markdown file
  std::string figures_dir;  // where SVG, .dat and .gp files go
  std::string command;      // the command that regenerates the report, quoted in it; empty: `pgbench report DIR`
  std::string notes_file;   // optional hand-written discussion, appended verbatim
  // the levels (test returns) whose first crossing the table of the sweep's own (not the
  // paper's) experiments gives; empty: their plants' own when they all share them, else none
  std::vector<double> levels;
  // `pgbench optimum` results: each table gets the mean optimality gap of the experiments whose
  // plant, initial controllers and test match one (report/optimality.hpp)
  std::vector<std::string> optima;
  // Renders one gnuplot script (the path of a .gp file, run in its own folder) to its SVG; true on success. The
  // library never runs a program itself: the command line passes one that runs gnuplot. Unset:
  // data and scripts are written, no figure is rendered.
  std::function<bool(const std::string& script)> render;
};

// Writes the report; returns the number of figures rendered. Throws ConfigError / OutputError.
int write_report(const ReportOptions& o);

}  // namespace pgbench
