#include "report/figures.hpp"

#include <algorithm>
#include <filesystem>

#include "io/output.hpp"

namespace pgbench::report {
namespace fs = std::filesystem;

std::string gnuplot_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string figure_markdown(bool rendered, const std::string& page, const std::string& figures_dir,
                            const std::string& id, const std::string& title) {
  const fs::path out_dir = fs::path(page).parent_path();
  const auto rel = [&](const std::string& file) {
    return fs::relative(fs::path(figures_dir) / file, out_dir.empty() ? fs::path(".") : out_dir).generic_string();
  };
  if (rendered) return "![" + title + "](" + rel(id + ".svg") + ")\n\n";
  return "*Figure not rendered: gnuplot is not installed (`apt-get install gnuplot-nox`). Its data and script are in "
         "`" +
         rel(id + ".dat") + "` and `" + rel(id + ".gp") + "`.*\n\n";
}

std::string legend_label(const std::string& label) {
  constexpr std::size_t kMax = 90;
  if (label.size() <= kMax) return label;
  // cut at the last ", " or " (" that leaves a whole clause, else at the last space
  std::size_t cut = std::string::npos;
  for (const char* sep : {", ", " ("}) {
    const auto at = label.rfind(sep, kMax);
    if (at != std::string::npos && at > kMax / 2 && (cut == std::string::npos || at > cut)) cut = at;
  }
  if (cut == std::string::npos) cut = label.rfind(' ', kMax);
  if (cut == std::string::npos || cut == 0) cut = kMax;
  return label.substr(0, cut) + " ...";
}

std::string gnuplot_preamble(const std::string& svg, int width, int height, std::size_t series) {
  // Okabe & Ito (2008), "Color Universal Design": blue, vermillion, bluish green, reddish purple,
  // orange, sky blue, black, and grey for the yellow
  static const char* const palette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                        "#E69F00", "#56B4E9", "#000000", "#999999"};
  constexpr std::size_t n = sizeof palette / sizeof palette[0];
  std::string gp = "set terminal svg size " + std::to_string(width) + "," + std::to_string(height) +
                   " dynamic noenhanced font 'sans,12'\nset output " + gnuplot_quote(svg) + "\n";
  for (std::size_t k = 0; k < std::max<std::size_t>(series, 1); ++k)
    gp += "set linetype " + std::to_string(k + 1) + " lc rgb '" + palette[k % n] + "' dashtype " +
          std::to_string(k / n + 1) + "\n";
  return gp;
}

bool curve_figure(const std::string& dir_name, const std::string& id, const std::string& title,
                  const std::vector<const Experiment*>& xs, bool logx, const Render& render, bool clip_runaway) {
  const fs::path dir(dir_name);
  std::string yrange, note;
  if (clip_runaway && !xs.empty()) {
    double worst_initial = 0.0, lowest = 0.0;
    for (const Experiment* x : xs) {
      worst_initial = std::min(worst_initial, x->initial);
      for (double v : x->curve.lo) lowest = std::min(lowest, v);
    }
    if (worst_initial < 0.0 && lowest < 10.0 * worst_initial) {
      yrange = "set yrange [" + format_double(2.0 * worst_initial) + ":*]\n";
      note = " (cut at " + format_double(2.0 * worst_initial) + ")";
    }
  }
  // data: one block per experiment (gnuplot index), columns episode mean lo hi
  std::string dat;
  double first_positive = 0.0;
  for (const Experiment* x : xs) {
    dat += "# " + x->label() + " (" + x->name + ")\n";
    for (std::size_t i = 0; i < x->curve.episode.size(); ++i) {
      const double e = x->curve.episode[i];
      if (e > 0 && (first_positive == 0.0 || e < first_positive)) first_positive = e;
      dat += format_double(e) + " " + format_double(x->curve.mean[i]) + " " + format_double(x->curve.lo[i]) + " " +
             format_double(x->curve.hi[i]) + "\n";
    }
    dat += "\n\n";
  }
  // a log axis has no 0: episode 0 sits at half the first evaluated episode, under a tick "0"
  const double zero_x = first_positive > 0.0 ? first_positive / 2.0 : 0.5;
  const std::string zero_at = format_double(zero_x);
  const std::string x_col = logx ? "($1 > 0 ? $1 : " + zero_at + ")" : "1";
  // the legend below the plot, one label per row, so that it hides no curve; the figure grows
  // to hold it (gnuplot reckons about 9 px per character of the longest label at 12 pt, 20 px a row)
  std::size_t longest = 0;
  for (const Experiment* x : xs) longest = std::max(longest, legend_label(x->label()).size());
  const int width = std::max(900, 250 + 9 * static_cast<int>(longest));
  const int height = 520 + 20 * static_cast<int>(xs.size());
  std::string gp = gnuplot_preamble(id + ".svg", width, height, xs.size()) + "set title " +
                   gnuplot_quote(title + note) + "\nset xlabel 'training episodes'\n" + yrange +
                   "set ylabel 'mean test cost'\nset key outside below maxcols 1\nset grid\n" +
                   std::string(logx ? "set logscale x\nset xrange [" + format_double(0.8 * zero_x) +
                                          ":*]\nset xtics add ('0' " + zero_at + ")\n"
                                    : "") +
                   "set style fill transparent solid 0.2 noborder\nplot ";
  for (std::size_t k = 0; k < xs.size(); ++k) {
    const std::string src = gnuplot_quote(id + ".dat") + " index " + std::to_string(k);
    gp += std::string(k ? ", \\\n     " : "") + src + " using " + x_col + ":3:4 with filledcurves lt " +
          std::to_string(k + 1) + " notitle, " + src + " using " + x_col + ":2 with lines lw 2 lt " +
          std::to_string(k + 1) + " title " + gnuplot_quote(legend_label(xs[k]->label()));
  }
  gp += "\n";
  write_output((dir / (id + ".dat")).string(), dat);
  write_output((dir / (id + ".gp")).string(), gp);
  return render && render((dir / (id + ".gp")).string());
}

bool lines_figure(const std::string& dir_name, const std::string& id, const std::string& title,
                  const std::string& xlabel, const std::string& ylabel, const std::vector<Series>& series,
                  const Render& render) {
  const fs::path dir(dir_name);
  std::string dat;
  for (const auto& s : series) {
    dat += "# " + s.title + "\n";
    for (std::size_t i = 0; i < s.x.size(); ++i) dat += format_double(s.x[i]) + " " + format_double(s.y[i]) + "\n";
    dat += "\n\n";
  }
  std::string gp = gnuplot_preamble(id + ".svg", 900, 520, series.size()) + "set title " + gnuplot_quote(title) +
                   "\nset xlabel " + gnuplot_quote(xlabel) + "\nset ylabel " + gnuplot_quote(ylabel) +
                   "\nset key outside right\nset grid\nplot ";
  for (std::size_t k = 0; k < series.size(); ++k)
    gp += std::string(k ? ", \\\n     " : "") + gnuplot_quote(id + ".dat") + " index " + std::to_string(k) +
          " using 1:2 with lines lw 2 lt " + std::to_string(k + 1) + " title " + gnuplot_quote(series[k].title);
  gp += "\n";
  write_output((dir / (id + ".dat")).string(), dat);
  write_output((dir / (id + ".gp")).string(), gp);
  return render && render((dir / (id + ".gp")).string());
}

}  // namespace pgbench::report
