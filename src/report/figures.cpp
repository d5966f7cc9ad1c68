#include "report/figures.hpp"

#include <algorithm>
#include <filesystem>

#include "io/output.hpp"

namespace pgbench::report {
namespace fs = std::filesystem;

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
  for (const Experiment* x : xs) {
    dat += "# " + x->name + "\n";
    for (std::size_t i = 0; i < x->curve.episode.size(); ++i) {
      if (logx && x->curve.episode[i] <= 0) continue;
      dat += format_double(x->curve.episode[i]) + " " + format_double(x->curve.mean[i]) + " " +
             format_double(x->curve.lo[i]) + " " + format_double(x->curve.hi[i]) + "\n";
    }
    dat += "\n\n";
  }
  std::string gp = "set terminal svg size 900,520 dynamic font 'sans,12'\nset output '" +
                   (dir / (id + ".svg")).string() + "'\nset title \"" + title + note +
                   "\"\nset xlabel 'training episodes'\n" + yrange +
                   "set ylabel 'mean test cost'\nset key bottom right\nset grid\n" +
                   std::string(logx ? "set logscale x\n" : "") + "set style fill transparent solid 0.2 noborder\nplot ";
  for (std::size_t k = 0; k < xs.size(); ++k) {
    const std::string src = "'" + (dir / (id + ".dat")).string() + "' index " + std::to_string(k);
    gp += std::string(k ? ", \\\n     " : "") + src + " using 1:3:4 with filledcurves lc " + std::to_string(k + 1) +
          " notitle, " + src + " using 1:2 with lines lw 2 lc " + std::to_string(k + 1) + " title '" + xs[k]->name +
          "'";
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
  std::string gp = "set terminal svg size 900,520 dynamic font 'sans,12'\nset output '" +
                   (dir / (id + ".svg")).string() + "'\nset title \"" + title + "\"\nset xlabel '" + xlabel +
                   "'\nset ylabel '" + ylabel + "'\nset key outside right\nset grid\nplot ";
  for (std::size_t k = 0; k < series.size(); ++k)
    gp += std::string(k ? ", \\\n     " : "") + "'" + (dir / (id + ".dat")).string() + "' index " + std::to_string(k) +
          " using 1:2 with lines lw 2 lc " + std::to_string(k + 1) + " title '" + series[k].title + "'";
  gp += "\n";
  write_output((dir / (id + ".dat")).string(), dat);
  write_output((dir / (id + ".gp")).string(), gp);
  return render && render((dir / (id + ".gp")).string());
}

}  // namespace pgbench::report
