// report/figures: the gnuplot scripts' pieces, checked by hand-made cases.
#include <catch2/catch.hpp>
#include <string>

#include "report/figures.hpp"

using pgbench::report::gnuplot_preamble;
using pgbench::report::gnuplot_quote;
using pgbench::report::legend_label;

TEST_CASE("figures: legend labels up to 90 characters stay whole, longer ones end at a clause", "[report]") {
  CHECK(legend_label("Table II: VPG-Rprop without baseline") == "Table II: VPG-Rprop without baseline");
  const std::string matched =
      "Table II, matched: VPG-GD with the optimal baseline, alpha = 0.2, gradient divided by N = 200 "
      "(estimator.scale = step_mean), the reading that reproduces the paper's VPG learning rates";
  // its " (" comes at character 93, so the cut is at the ", " before "gradient"
  CHECK(legend_label(matched) == "Table II, matched: VPG-GD with the optimal baseline, alpha = 0.2 ...");
  // no clause break past the middle: the last space within 90 characters
  const std::string words(200, 'a');
  CHECK(legend_label(words) == words.substr(0, 90) + " ...");
  CHECK(legend_label(std::string(40, 'b') + " " + std::string(100, 'c')) == std::string(40, 'b') + " ...");
}

TEST_CASE("figures: gnuplot strings are single-quoted with '' for a quote, and the palette skips yellow", "[report]") {
  CHECK(gnuplot_quote("the paper's") == "'the paper''s'");
  const std::string gp = gnuplot_preamble("out/x.svg", 900, 520, 9);
  CHECK(gp.find("set terminal svg size 900,520 dynamic noenhanced") == 0);
  CHECK(gp.find("set output 'out/x.svg'") != std::string::npos);
  CHECK(gp.find("set linetype 1 lc rgb '#0072B2' dashtype 1") != std::string::npos);
  CHECK(gp.find("#F0E442") == std::string::npos);                                     // Okabe-Ito's yellow
  CHECK(gp.find("set linetype 9 lc rgb '#0072B2' dashtype 2") != std::string::npos);  // the colours again, dashed
}
