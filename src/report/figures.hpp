#pragma once
// The report's figures: data (.dat) and gnuplot script (.gp) files written beside each other,
// then rendered to SVG by the caller's callback (the library never runs a program itself). A
// script names its data and its SVG without a folder: it runs in its own folder, so that
// `cd figures && gnuplot x.gp` redraws x.svg after an edit, wherever the report was made.
#include <functional>
#include <string>
#include <vector>

#include "report/experiments.hpp"

namespace pgbench::report {

// Runs the script at this path in the script's own folder; true when it drew its SVG.
using Render = std::function<bool(const std::string& script)>;

// The start of every figure's gnuplot script: an SVG terminal of width x height pixels writing
// `svg`, text taken literally (no enhanced-text markup: '_' stays '_'), and line types 1..series
// from the Okabe-Ito colour-blind-safe palette without its yellow (hard to read on white); past
// its eight colours the same colours come back dashed.
std::string gnuplot_preamble(const std::string& svg, int width, int height, std::size_t series);
// A legend's text: `label` itself up to 90 characters, else cut after its last whole clause
// (at ", " or " (") within them, with " ..." (the .dat file keeps the whole label).
std::string legend_label(const std::string& label);
// The Markdown of figure `id` in a page written to `page` with its figures in `figures_dir`: the
// SVG when rendered, else a note naming its data and script (paths relative to the page).
std::string figure_markdown(bool rendered, const std::string& page, const std::string& figures_dir,
                            const std::string& id, const std::string& title);
// `s` as a gnuplot single-quoted string ('' stands for ').
std::string gnuplot_quote(const std::string& s);

// Learning curves: mean test cost with its 95% band, one per experiment, as `dir`/`id`.svg, each
// titled by its label (description, else name). On a log x axis episode 0 is drawn at half the
// first evaluated episode, with its own tick "0". True when rendered (render is set and succeeded). clip_runaway: when
// some curve falls below 10 times the worst initial cost (gains that ran off on an unbounded plant), the y axis stops
// at twice the worst initial cost, so that the other curves stay readable; the title says so.
bool curve_figure(const std::string& dir, const std::string& id, const std::string& title,
                  const std::vector<const Experiment*>& xs, bool logx, const Render& render, bool clip_runaway = false);

// Lines y_k(x), one per series, with labels and axis titles, as `dir`/`id`.svg.
struct Series {
  std::string title;
  std::vector<double> x, y;
};
bool lines_figure(const std::string& dir, const std::string& id, const std::string& title, const std::string& xlabel,
                  const std::string& ylabel, const std::vector<Series>& series, const Render& render);

}  // namespace pgbench::report
