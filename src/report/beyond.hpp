#pragma once
// `pgbench report --beyond`: the "Beyond the paper" page. Every method of a sweep at its tuned
// setting beside the paper's best methods, per task (noise-free and noisy plant), with rliable's
// aggregates over the per-repeat results (Agarwal et al., NeurIPS 2021): interquartile means
// with stratified-bootstrap confidence intervals, the probability of improvement over a
// baseline, performance profiles, and the learning curves; every method's distance from the best
// linear controller (the optimality gap, report/optimality.hpp); and the tuning sweep that chose
// each method's setting, with the rule that chose it. The same page serves any plant.
#include <string>
#include <vector>

#include "report/figures.hpp"

namespace pgbench {

struct BeyondOptions {
  std::string results_dir;             // the reported sweep (presets/beyond/sweep.json)
  std::string tuning_dir;              // the tuning folder (pgbench tune or a sweep); empty: none
  std::string output;                  // Markdown file
  std::string figures_dir;             // SVG, .dat and .gp files
  std::string command;                 // the command that regenerates the page, quoted in it
  std::string notes_file;              // optional hand-written findings, {{names}} filled (report/findings.hpp)
  std::string values_output;           // optional: every named value a findings file may quote, as JSON
  std::string baseline = "vpg-rprop";  // the method the probability of improvement compares with
  // The page's title; empty: the cart-pole's "Beyond the paper" title.
  std::string title;
  // test returns whose first crossing the tables give; empty: the plants' own when the
  // experiments share them (the cart-pole's -120 and -80), else none
  std::vector<double> levels;
  std::vector<std::string> optima;       // `pgbench optimum` files (the optimality gap)
  std::string figure_prefix = "beyond";  // figure file names: PREFIX-profile.svg, ...
  report::Render render;
};

// Writes the page; returns the number of figures rendered. Throws ConfigError / InputError /
// OutputError.
int write_beyond_report(const BeyondOptions& o);

}  // namespace pgbench
