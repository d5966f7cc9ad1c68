#include "report/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "config/load.hpp"
#include "core/error.hpp"
#include "core/input.hpp"
#include "io/output.hpp"
#include "io/paper_file.hpp"
#include "io/sweep_index.hpp"
#include "pgbench/paper_numbers.hpp"
#include "registry/registry.hpp"
#include "report/experiments.hpp"
#include "report/figures.hpp"
#include "report/optimality.hpp"
#include "report/paper.hpp"
#include "rollout/rollout.hpp"

namespace pgbench {
namespace fs = std::filesystem;
namespace {
using namespace report;

class Report {
 public:
  explicit Report(const ReportOptions& o) : o_(o) {}

  int run() {
    load();
    std::error_code ec;
    fs::create_directories(o_.figures_dir, ec);
    if (ec) throw OutputError("cannot create " + o_.figures_dir);
    std::ostringstream md;
    header(md);
    if (single_) {  // one train result: its table and learning curve
      own_experiments(md);
      md << notes_;
      write_output(o_.output, md.str());
      return figures_;
    }
    for (const auto& t : paper_.at("tables")) table(md, t);
    own_experiments(md);
    bool paper_figures = false;
    for (const auto& f : paper_.at("figures"))
      for (const auto& n : f.at("experiments")) paper_figures = paper_figures || find(n.get<std::string>());
    if (paper_figures) {
      md << "## Learning curves\n\nMean test cost over repeats with its 95% bootstrap confidence band.\n\n";
      for (const auto& f : paper_.at("figures")) figure(md, f);
    }
    figure2(md);
    if (paper_present_ > 0) {
      paper_findings(md, ex_, paper_);
      paper_readings(md, ex_, paper_);
    }
    md << notes_;
    write_output(o_.output, md.str());
    return figures_;
  }

 private:
  static constexpr const char* kFigure2 = "figure2-vpg-rprop-1500";

  void load() {
    // the results first: a wrong folder is the likeliest mistake
    std::error_code ec;
    single_ = fs::is_regular_file(o_.results_dir, ec);
    if (!single_ && !fs::is_directory(o_.results_dir, ec)) read_sweep_index(o_.results_dir);  // it names the problem
    if (!o_.notes_file.empty()) notes_ = read_input_file(o_.notes_file);
    paper_ = o_.paper_file.empty() ? parse_paper_numbers(kPaperNumbersJson, "the compiled-in paper numbers")
                                   : read_paper_numbers(o_.paper_file);
    ex_ = single_ ? load_train_result(o_.results_dir, index_) : load_experiments(o_.results_dir, index_);
    optima_ = load_optima(o_.optima);
    if (single_) return;  // not a sweep: none of the paper's experiments
    // the paper's experiments: its tables' rows, its figures', Figure 2's and the readings'
    for (const auto& t : paper_.at("tables"))
      for (const auto& r : t.at("rows")) paper_ids_.insert(r.at("experiment").get<std::string>());
    for (const auto& f : paper_.at("figures"))
      for (const auto& n : f.at("experiments")) paper_ids_.insert(n.get<std::string>());
    paper_ids_.insert(kFigure2);
    for (const auto& n : reading_experiments()) paper_ids_.insert(n);
    for (const auto& id : paper_ids_) paper_present_ += find(id) ? 1u : 0u;
  }

  const Experiment* find(const std::string& name) const {
    const auto it = ex_.find(name);
    return it == ex_.end() ? nullptr : &it->second;
  }

  std::string rel_figure(const std::string& file) const {
    const fs::path out_dir = fs::path(o_.output).parent_path();
    return fs::relative(fs::path(o_.figures_dir) / file, out_dir.empty() ? fs::path(".") : out_dir).generic_string();
  }

  // "2.5 minutes", "12 seconds" under a minute, "0.25 seconds" under ten
  static std::string duration_text(double seconds) {
    if (seconds >= 60.0) return f1(seconds / 60.0) + " minutes";
    if (seconds < 10.0) return significant(seconds, 2) + " seconds";
    const long s = std::lround(seconds);
    return std::to_string(s) + " seconds";
  }

  // "took 2.9 minutes on 2 threads"; for results gathered from jobs of more than one run (a
  // resumed sweep, merged shards) the time is the sum of the jobs' wall times, and says so
  static std::string time_text(const Json& ctx) {
    const std::string took = duration_text(ctx.at("wall_time_s").get<double>());
    if (const auto j = ctx.find("summed_jobs"); j != ctx.end())
      return "'s " + std::to_string(j->get<int>()) + " jobs took " + took +
             " in total, the sum of their wall times (it ran in parts, resumed or merged)";
    const int threads = ctx.at("threads").get<int>();
    return " took " + took + " on " + std::to_string(threads) + (threads == 1 ? " thread" : " threads");
  }

  // the experiments in sweep order
  std::vector<const Experiment*> in_sweep_order(bool paper) const {
    std::vector<const Experiment*> xs;
    for (const auto& e : index_.at("experiments")) {
      const Experiment* x = find(e.at("name").get<std::string>());
      if (x && paper_ids_.count(x->name) == (paper ? 1u : 0u)) xs.push_back(x);
    }
    return xs;
  }

  void header(std::ostringstream& md) const {
    const Json& ctx = index_.at("context");
    int repeats = 0, episodes = 0;
    if (!index_.at("experiments").empty()) {
      // the protocol of the first experiment in sweep order
      const Json& c =
          ex_.at(index_.at("experiments").at(0).at("name").get<std::string>()).file.doc.at("config").at("protocol");
      repeats = c.at("repeats").get<int>();
      episodes = c.at("episodes").get<int>();
    }
    // "a full run of every experiment" only when every experiment of the paper's is here
    const bool full = paper_present_ == paper_ids_.size();
    const std::string paper_source =
        o_.paper_file.empty() ? "compiled into pgbench from `docs/paper-numbers.json`" : "from `" + o_.paper_file + "`";
    md << "# "
       << (paper_present_ > 0 ? "Reproduction of Riedmiller, Peters & Schaal (2007)"
           : single_          ? "Report of a train result"
                              : "Report of a sweep")
       << "\n\n<!-- generated by `pgbench report`; do not edit by hand -->\n\n";
    if (single_)
      md << "This page is generated by pgbench from the train result `" << o_.results_dir << "` (";
    else if (full)
      md << "This page is generated by pgbench from a full run of every experiment in `presets/paper/sweep.json` (";
    else
      md << "This page is generated by pgbench from the sweep in `" << o_.results_dir << "` (";
    if (single_) {
      md << repeats << (repeats == 1 ? " repeat x " : " repeats x ") << episodes << " episodes)";
    } else {
      md << ex_.size() << " experiments";
      if (!full && paper_present_ > 0)
        md << ", " << paper_present_ << " of them among the paper's " << paper_ids_.size();
      md << ", " << repeats << " repeats x " << episodes << " episodes each, unless an experiment says otherwise)";
    }
    md << ". Regenerate it, with its figures, with\n\n```sh\n"
       << (o_.command.empty() ? "pgbench report " + o_.results_dir : o_.command) << "\n```\n\n"
       << (single_ ? "The run that wrote it" : "The sweep") << time_text(ctx) << " (host `"
       << ctx.at("host").get<std::string>() << "`, " << ctx.at("date").get<std::string>() << ", pgbench "
       << ctx.at("pgbench_version").get<std::string>() << ", commit `" << ctx.at("git_commit").get<std::string>()
       << "`).";
    if (paper_present_ > 0)
      md << " The paper's numbers are " << paper_source << ": " << paper_.at("source").get<std::string>();
    md << "\n\n"
       << "Columns give the first evaluation episode at which the mean test cost over repeats reaches the level "
       << "(\"-\": never within the run), the best value of the mean curve and its value at the end.";
    if (!single_)
      md << " All runs of one seed share their initial controllers and test sets, so rows are paired comparisons.";
    if (paper_present_ > 0)
      md << " The experiments marked *matched* keep the paper's α but divide the gradient by the episode length N "
            "(`estimator.scale: step_mean`); see [which reading matches the paper](#which-reading-matches-the-paper).";
    for (const auto& o : optima_) {
      double sum = 0.0;
      for (double c : o.costs) sum += c;
      md << " The last column is the mean over repeats of the optimality gap (J_best - J_final)/|J_best| of the "
            "repeats' final controllers, against the best linear controller of the same repeat's test set, found by "
            "`pgbench optimum` ("
         << o.budget << "; `" << fs::path(o.file).filename().string() << "`, mean best cost "
         << f1(sum / static_cast<double>(o.costs.size())) << " over " << o.costs.size()
         << " test sets); n/a: an experiment on another plant or test.";
    }
    md << "\n\n";
  }

  // The sweep's experiments that are not the paper's: one table, and their learning curves in
  // figures of at most eight (the palette's colours).
  void own_experiments(std::ostringstream& md) {
    const auto xs = in_sweep_order(false);
    if (xs.empty()) return;
    md << "## " << (paper_present_ > 0 ? "The sweep's other experiments" : "Experiments") << "\n\n";
    const std::vector<Level> levels = table_levels(o_.levels, xs);
    const bool gaps = !optima_.empty() || std::any_of(xs.begin(), xs.end(), [this](const Experiment* x) {
      return repeat_gaps(*x, optima_).has_value();
    });
    md << "| experiment | method | repeats x episodes |";
    for (const auto& l : levels) md << " " << level_header(l.name) << " |";
    md << " initial | best | final | diverged |" << (gaps ? " gap to optimum |" : "") << "\n|---|---|---:|";
    for (std::size_t i = 0; i < levels.size(); ++i) md << "---:|";
    md << "---:|---:|---:|---:|" << (gaps ? "---:|" : "") << "\n";
    for (const Experiment* x : xs) {
      const Json& c = x->file.doc.at("config");
      const std::string method = c.at("estimator").at("method").get<std::string>();
      const Json& idx = index_entry(x->name);
      // null for a direct-search method ("" in an index of an earlier version)
      const auto u = idx.find("updater");
      const std::string updater = u != idx.end() && u->is_string() ? u->get<std::string>() : "";
      md << "| " << (x->description.empty() ? "" : x->description + " ") << "`" << x->name << "` | " << method
         << (updater.empty() ? "" : "-" + updater) << " | " << x->repeats << " x "
         << episodes_text(c.at("protocol").at("episodes").get<int>()) << " |";
      for (const auto& l : levels) md << " " << episodes_text(x->reach(l.value)) << " |";
      md << " " << f1(x->initial) << " | " << f1(x->best) << " | " << f1(x->final_cost) << " | " << x->diverged << "/"
         << x->repeats << " |";
      if (gaps) md << " " << gap_cell(*x) << " |";
      md << "\n";
    }
    md << "\n";
    constexpr std::size_t kPerFigure = 8;
    const std::size_t figures = (xs.size() + kPerFigure - 1) / kPerFigure;
    for (std::size_t f = 0; f < figures; ++f) {
      const std::vector<const Experiment*> part(
          xs.begin() + static_cast<std::ptrdiff_t>(f * kPerFigure),
          xs.begin() + static_cast<std::ptrdiff_t>(std::min(xs.size(), (f + 1) * kPerFigure)));
      double last = 0.0;
      for (const Experiment* x : part)
        if (!x->curve.episode.empty()) last = std::max(last, x->curve.episode.back());
      const std::string base = single_ ? fs::path(o_.results_dir).stem().string() + "-curves" : "sweep-curves";
      const std::string id = figures == 1 ? base : base + "-" + std::to_string(f + 1);
      const std::string title =
          figures == 1 ? "Learning curves"
                       : "Learning curves (" + std::to_string(f + 1) + " of " + std::to_string(figures) + ")";
      // a logarithmic episode axis once the run is long enough for the early episodes to matter
      figure_for(md, id, title, part, last >= 5000.0);
    }
  }

  const Json& index_entry(const std::string& name) const {
    for (const auto& e : index_.at("experiments"))
      if (e.at("name") == name) return e;
    throw ConfigError("index.json lists no experiment " + name);
  }

  // One of the paper's tables, with the rows whose experiments ran (none: no table).
  void table(std::ostringstream& md, const Json& t) const {
    if (std::none_of(t.at("rows").begin(), t.at("rows").end(),
                     [this](const Json& r) { return find(r.at("experiment").get<std::string>()) != nullptr; }))
      return;
    std::vector<double> levels;
    for (const auto& l : t.at("levels")) levels.push_back(l.get<double>());
    md << "## " << t.at("title").get<std::string>() << "\n\n| experiment |";
    for (double l : levels) md << " > " << f1(l).substr(0, f1(l).size() - 2) << " paper | ours |";
    const bool gaps = !optima_.empty();
    md << " best paper | ours | ours final | initial | diverged |" << (gaps ? " gap to optimum |" : "") << "\n|---|";
    for (std::size_t i = 0; i < levels.size(); ++i) md << "---:|---:|";
    md << "---:|---:|---:|---:|---:|" << (gaps ? "---:|" : "") << "\n";
    for (const auto& r : t.at("rows")) {
      const std::string name = r.at("experiment").get<std::string>();
      const Experiment* x = find(name);
      if (!x) continue;
      const Json& p = r.at("paper");
      md << "| " << r.at("label").get<std::string>() << " (`" << name << "`) |";
      for (double l : levels) {
        const std::string key = f1(l).substr(0, f1(l).size() - 2);
        md << " " << (p.contains(key) ? paper_episodes(p.at(key)) : "") << " | " << episodes_text(x->reach(l)) << " |";
      }
      std::string paper_best = p.at("best").is_null() ? "" : f1(p.at("best").get<double>());
      if (r.contains("paper_text")) paper_best = r.at("paper_text").get<std::string>();
      md << " " << paper_best << " | " << f1(x->best) << " | " << f1(x->final_cost) << " | " << f1(x->initial) << " | "
         << x->diverged << "/" << x->repeats << " |";
      if (gaps) md << " " << gap_cell(*x) << " |";
      md << "\n";
    }
    md << "\n";
  }
  // the mean over repeats of the per-repeat optimality gap (a diverged run's is +inf: the mean is
  // then inf), or "n/a" when no optimum matches the experiment's plant, initial controllers and test
  std::string gap_cell(const Experiment& x) const {
    const auto g = repeat_gaps(x, optima_);
    if (!g) return "n/a";
    if (g->per_repeat.empty()) return "-";
    double sum = 0.0;
    for (double v : g->per_repeat) sum += v;
    return gap_text(sum / static_cast<double>(g->per_repeat.size()));
  }

  bool gnuplot(const std::string& script_file) const { return o_.render && o_.render(script_file); }

  // One of the paper's figures with the curves of its experiments that ran (none: no figure).
  void figure(std::ostringstream& md, const Json& f) {
    std::vector<const Experiment*> xs;
    for (const auto& n : f.at("experiments"))
      if (const Experiment* x = find(n.get<std::string>())) xs.push_back(x);
    if (xs.empty()) return;
    md << "### " << f.at("title").get<std::string>() << "\n\n";
    figure_for(md, f.at("id").get<std::string>(), f.at("title").get<std::string>(), xs, f.value("logx", false));
  }

  void figure_for(std::ostringstream& md, const std::string& id, const std::string& title,
                  const std::vector<const Experiment*>& xs, bool logx) {
    const bool rendered = curve_figure(o_.figures_dir, id, title, xs, logx, o_.render);
    figures_ += rendered ? 1 : 0;
    md << figure_markdown(rendered, o_.output, o_.figures_dir, id, title);
  }

  void figure2(std::ostringstream& md) {
    const Experiment* x = find(kFigure2);
    if (!x) return;
    // the episodes this run learned for (the paper's: 1,500)
    const std::string learned = episodes_text(x->file.doc.at("config").at("protocol").at("episodes").get<int>());
    md << "### Figure 2: an initial controller and one learned by VPG-Rprop in " << learned << " episodes\n\n";
    // the repeat whose initial test cost is nearest the paper's example (-384)
    const auto& runs = x->file.runs;
    std::size_t pick = 0;
    double dist = 1e300;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const RunResult& r = runs[i].run;
      if (r.diverged || r.failed() || r.eval_costs.empty()) continue;  // status "ok" only
      const double c = r.eval_costs.front();
      if (std::abs(c + 384.0) < dist) {
        dist = std::abs(c + 384.0);
        pick = i;
      }
    }
    if (runs.empty()) return;
    const RunResult& run = runs[pick].run;
    Config cfg;
    apply_json(x->file.doc.at("config"), cfg, "figure2 config");
    const auto plant = make_plant(cfg);
    // the paper's Figure 2 starts the cart-pole at rest, 0.5 m from the centre
    const std::size_t position = plant->spec().state_index("position");
    std::vector<EpisodeSpec> specs(2);
    specs[0].gains = x->file.layout.gains_of(run.initial_params);
    specs[1].gains = x->file.layout.gains_of(run.final_params);
    specs[0].start = specs[1].start = State(plant->spec().state_dim(), 0.0);
    if (position < plant->spec().state_dim()) specs[0].start[position] = specs[1].start[position] = 0.5;
    const int steps = 1000;
    std::vector<Trajectory> tr;
    rollout(*plant, specs, steps, true, tr);
    const double c0 = run.eval_costs.front(), c1 = run.eval_costs.back();
    const fs::path dir(o_.figures_dir);
    std::string dat = "# step position_initial position_learned\n";
    for (int t = 0; t <= steps; ++t) {
      const auto ti = static_cast<std::size_t>(t);
      const auto at = [&](const Trajectory& e) {
        return ti <= static_cast<std::size_t>(e.length) ? format_double(e.state(ti)[position]) : std::string("NaN");
      };
      dat += std::to_string(t) + " " + at(tr[0]) + " " + at(tr[1]) + "\n";
    }
    const std::string gp = gnuplot_preamble("figure2.svg", 900, 420, 2) +
                           "set title 'Cart position from (0, 0, 0.5 m, 0)'\nset xlabel 'time steps (0.02 s)'\n"
                           "set ylabel 'position [m]'\nset grid\nplot " +
                           gnuplot_quote("figure2.dat") + " using 1:2 with lines lw 2 lt 1 title 'initial (test cost " +
                           f1(c0) +
                           ")', '' using 1:3 with lines lw 2 lt 2 "
                           "title 'after " +
                           learned + " episodes of VPG-Rprop (test cost " + f1(c1) + ")'\n";
    write_output((dir / "figure2.dat").string(), dat);
    write_output((dir / "figure2.gp").string(), gp);
    auto settle = [&](const Trajectory& t) {
      // first step after which the state stays in the target
      int last_out = -1;
      for (std::size_t k = 0; k < t.rewards.size(); ++k)
        if (t.rewards[k] != 0.0) last_out = static_cast<int>(k);
      return last_out + 1 < static_cast<int>(t.rewards.size()) ? std::to_string(last_out + 2) : std::string("never");
    };
    md << "Repeat " << pick << " (initial test cost " << f1(c0) << "; the paper's example: -384) reaches " << f1(c1)
       << " after " << learned << " episodes (the paper's: -89" << (learned == "1,500" ? "" : " after 1,500")
       << "). From the start state (0, 0, 0.5 m, 0), the initial controller "
       << "holds the target from step " << settle(tr[0]) << " on, and the learned one from step " << settle(tr[1])
       << " (the paper: about 700 and 200).\n\n";
    if (gnuplot((dir / "figure2.gp").string())) {
      ++figures_;
      md << "![Figure 2](" << rel_figure("figure2.svg") << ")\n\n";
    } else {
      md << "*Figure not rendered: gnuplot is not installed. Data: `" << rel_figure("figure2.dat") << "`.*\n\n";
    }
  }

  ReportOptions o_;
  Json paper_, index_;
  std::string notes_;
  Experiments ex_;
  std::vector<Optimum> optima_;
  std::set<std::string> paper_ids_;  // the paper's experiments (the paper numbers' and the readings')
  std::size_t paper_present_ = 0;    // how many of them the sweep has
  bool single_ = false;              // a train result, not a sweep's folder
  int figures_ = 0;
};

}  // namespace

int write_report(const ReportOptions& o) {
  check_writable(o.output);
  return Report(o).run();
}

}  // namespace pgbench
