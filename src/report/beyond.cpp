#include "report/beyond.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "config/load.hpp"
#include "core/config_key.hpp"
#include "core/error.hpp"
#include "core/file_kind.hpp"
#include "core/input.hpp"
#include "io/output.hpp"
#include "registry/registry.hpp"
#include "report/beyond_rows.hpp"
#include "report/beyond_tuning.hpp"
#include "report/findings.hpp"
#include "report/optimality.hpp"
#include "stats/aggregate.hpp"
#include "stats/stats.hpp"

namespace pgbench {
namespace fs = std::filesystem;
namespace {
using namespace report;

constexpr int kResamples = 2000;
constexpr std::uint64_t kSeed = 20211206;  // the bootstrap streams (rliable's paper date)

std::string ci_text(const Interval& i, std::string (*fmt)(double)) { return "[" + fmt(i.lo) + ", " + fmt(i.hi) + "]"; }

class Beyond {
 public:
  explicit Beyond(const BeyondOptions& o) : o_(o) {}

  int run() {
    ex_ = load_experiments(o_.results_dir, index_);
    optima_ = load_optima(o_.optima);
    for (const auto& e : index_.at("experiments")) {
      rows_.push_back(make_row(ex_.at(e.at("name").get<std::string>()), false));
      rows_.back().gaps = repeat_gaps(*rows_.back().x, optima_);
      rows_.back().scores = repeat_scores(*rows_.back().x, optima_);
    }
    if (!o_.tuning_dir.empty()) {
      // the picks of `pgbench tune`, when the tuning folder is one
      const std::string picks = (fs::path(o_.tuning_dir) / kTunePicksName).string();
      std::error_code ec;
      if (fs::exists(picks, ec)) picks_ = read_tune_picks(picks);
      tuning_ex_ = load_experiments(o_.tuning_dir, tuning_index_);
      for (const auto& e : tuning_index_.at("experiments"))
        tuning_.push_back(make_row(tuning_ex_.at(e.at("name").get<std::string>()), true));
    }
    std::vector<const Experiment*> xs;
    for (const auto& r : rows_) xs.push_back(r.x);
    levels_ = table_levels(o_.levels, xs);
    for (const auto& r : rows_) {
      if (std::find(methods_.begin(), methods_.end(), r.method) == methods_.end()) methods_.push_back(r.method);
      if (std::find(tasks_.begin(), tasks_.end(), r.noise) == tasks_.end()) tasks_.push_back(r.noise);
    }
    std::sort(tasks_.begin(), tasks_.end());
    std::error_code ec;
    fs::create_directories(o_.figures_dir, ec);
    if (ec) throw OutputError("cannot create " + o_.figures_dir);
    std::ostringstream md;
    header(md);
    for (const double t : tasks_) task_table(md, t);
    optimality(md);
    aggregates(md);
    profile(md);
    curves(md);
    tuning(md);
    const NamedValues values = named_values();
    if (!o_.values_output.empty()) {
      Json j = envelope(FileKind::kReportValues);
      j["values"] = Json::object();
      for (const auto& [k, v] : values) j["values"][k] = v;
      write_output(o_.values_output, dump_json(j));
    }
    if (!o_.notes_file.empty()) md << fill_findings(read_input_file(o_.notes_file), values, o_.notes_file);
    write_output(o_.output, md.str());
    return figures_;
  }

 private:
  // a task's name: the plant at its noise level ("plant" for a plant without one, the LQR)
  std::string task(double noise) const {
    return rows_.front().config.at("plant").contains("noise_level") ? task_name(noise) : std::string("plant");
  }
  const Row* find(const std::string& method, double noise) const {
    for (const auto& r : rows_)
      if (r.method == method && r.noise == noise) return &r;
    return nullptr;
  }
  // whether any row has scores normalised by its task's optimum (else no pooled aggregates), and
  // whether a method has them on every task (else it is left out of them)
  bool scored() const {
    return std::any_of(rows_.begin(), rows_.end(), [](const Row& r) { return r.scores.has_value(); });
  }
  bool scored(const std::string& method) const {
    for (const double t : tasks_) {
      const Row* r = find(method, t);
      if (!r || !r->scores || r->scores->per_repeat.empty()) return false;
    }
    return true;
  }
  // what a diverged run counts as: its task's worst score over every scored run of every method,
  // and never better than 0 (its initial controller)
  double worst_score(double task) const {
    double worst = 0.0;
    for (const auto& r : rows_)
      if (r.noise == task && r.scores)
        for (const auto& v : r.scores->per_repeat)
          if (v) worst = std::min(worst, *v);
    return worst;
  }
  // repeats left out of the scores: a sampled initial return at or above the optimum's
  int unscored_runs() const {
    int n = 0;
    for (const auto& r : rows_)
      if (r.scores && scored(r.method)) n += r.scores->unscored;
    return n;
  }
  std::vector<double> task_scores(const Row& r) const {
    std::vector<double> v;
    for (const auto& s : r.scores->per_repeat) v.push_back(s ? *s : worst_score(r.noise));
    return v;
  }
  // per task, the method's per-repeat scores s = (R - R0)/(R* - R0), a diverged run at its task's
  // worst; tasks without the method are left out
  TaskScores scores(const std::string& method) const {
    TaskScores s;
    for (const double t : tasks_)
      if (const Row* r = find(method, t)) s.push_back(task_scores(*r));
    return s;
  }
  int diverged_runs() const {
    int n = 0;
    for (const auto& r : rows_)
      if (r.scores && scored(r.method))
        for (const auto& v : r.scores->per_repeat) n += v ? 0 : 1;
    return n;
  }

  // A task's name in a findings file: "noise-free", "noisy" (with its level when there are
  // several noisy tasks, "noisy-0.05"), or "plant" for a plant without a noise level.
  std::string task_id(double noise) const {
    if (!rows_.front().config.at("plant").contains("noise_level")) return "plant";
    if (noise == 0.0) return "noise-free";
    const auto noisy = std::count_if(tasks_.begin(), tasks_.end(), [](double t) { return t > 0.0; });
    return noisy > 1 ? "noisy-" + format_double(noise) : std::string("noisy");
  }
  static std::string percent(double gap) {
    if (!std::isfinite(gap)) return gap_text(gap);
    char b[32];
    // "0.0031%" for a gap under 0.1% (the double integrator's), "8.1%" under 10%, "331%" above
    std::snprintf(b, sizeof b,
                  std::abs(gap) < 0.001 ? "%.2g%%"
                  : std::abs(gap) < 0.1 ? "%.1f%%"
                                        : "%.0f%%",
                  100.0 * gap);
    return b;
  }

  // Every value a findings file may quote (report/findings.hpp), formatted as the tables print
  // it: <method>.<task>.<quantity> for each table cell, <method>.pooled.* for the aggregates,
  // <method>.tuning.* for the tuning, and best.<task>.<quantity> and worst.<task>.<quantity>
  // for the methods that lead and trail a column.
  NamedValues named_values() const {
    NamedValues v;
    const Row* base_row = nullptr;
    for (const double t : tasks_) {
      const std::string tid = task_id(t);
      const Row* base = find(o_.baseline, t);
      // the leaders of the columns: higher is better for costs and scores, lower for gaps and episodes
      // (ties: every leader, "cmaes, cmaes-crn and snes")
      struct Leaders {
        double key = 0.0;
        std::vector<std::string> methods;
        std::string value;  // as the table prints it
      };
      std::map<std::string, Leaders> best, worst;
      const auto record = [](auto& table, const std::string& q, double key, const std::string& m,
                             const std::string& text) {
        auto it = table.find(q);
        if (it == table.end() || key > it->second.key)
          table[q] = {key, {m}, text};
        else if (key == it->second.key)
          it->second.methods.push_back(m);
      };
      const auto lead = [&](const std::string& q, double x, const std::string& m, bool higher,
                            const std::string& text) {
        if (!std::isfinite(x)) return;
        record(best, q, higher ? x : -x, m, text);
        record(worst, q, higher ? -x : x, m, text);
      };
      for (const auto& m : methods_) {
        const Row* r = find(m, t);
        if (!r) continue;
        base_row = base_row ? base_row : r;
        const Experiment& x = *r->x;
        const std::string p = m + "." + tid + ".";
        const double iqm = interquartile_mean(r->finals);
        v[p + "initial"] = cost_text(x.initial);
        v[p + "best"] = cost_text(x.best);
        v[p + "final"] = cost_text(x.final_cost);
        v[p + "iqm_final"] = cost_text(iqm);
        v[p + "diverged"] = std::to_string(x.diverged) + "/" + std::to_string(x.repeats);
        v[p + "setting"] = setting(*r);
        lead("iqm_final", iqm, m, true, v[p + "iqm_final"]);
        lead("final", x.final_cost, m, true, v[p + "final"]);
        for (const auto& l : levels_) {
          const auto e = x.reach(l.value);
          v[p + "reach" + format_double(l.value)] = episodes_text(e);
          if (e) lead("reach" + format_double(l.value), *e, m, false, episodes_text(e));
        }
        if (base && m != o_.baseline)
          v[p + "p_better"] = f2(probability_of_improvement(TaskScores{r->finals}, TaskScores{base->finals}));
        if (r->gaps && !r->gaps->per_repeat.empty()) {
          std::vector<double> g = r->gaps->per_repeat;
          std::sort(g.begin(), g.end());
          const double gi = interquartile_mean(g);
          v[p + "iqm_gap"] = gap_text(gi);
          v[p + "iqm_gap%"] = percent(gi);
          v[p + "best_gap%"] = percent(g.front());
          v[p + "worst_gap%"] = percent(g.back());
          lead("iqm_gap", gi, m, false, v[p + "iqm_gap"]);
        }
        if (r->scores && !r->scores->per_repeat.empty()) {
          const double sc = interquartile_mean(task_scores(*r));
          v[p + "iqm_score"] = f3(sc);
          lead("iqm_score", sc, m, true, v[p + "iqm_score"]);
        }
      }
      const auto names = [](const std::vector<std::string>& n) {
        std::string s;
        for (std::size_t i = 0; i < n.size(); ++i) s += (i == 0 ? "" : i + 1 == n.size() ? " and " : ", ") + n[i];
        return s;
      };
      // with .value, the leaders' value (for the episodes to a level: of the methods that reach it)
      for (const auto& [q, b] : best) {
        v["best." + tid + "." + q] = names(b.methods);
        v["best." + tid + "." + q + ".value"] = b.value;
      }
      for (const auto& [q, w] : worst) {
        v["worst." + tid + "." + q] = names(w.methods);
        v["worst." + tid + "." + q + ".value"] = w.value;
      }
    }
    if (base_row) v["initial"] = cost_text(base_row->x->initial);
    if (scored()) {
      const bool base_scored = scored(o_.baseline);
      const TaskScores base = base_scored ? scores(o_.baseline) : TaskScores{};
      std::pair<double, std::string> best{-INFINITY, ""};
      for (const auto& m : methods_) {
        if (!scored(m)) continue;
        const TaskScores fin = scores(m);
        const double iqm = interquartile_mean(fin);
        v[m + ".pooled.iqm_score"] = f3(iqm);
        if (base_scored && m != o_.baseline) v[m + ".pooled.p_better"] = f2(probability_of_improvement(fin, base));
        if (iqm > best.first) best = {iqm, m};
      }
      if (!best.second.empty()) {
        v["best.pooled.iqm_score"] = best.second;
        v["best.pooled.iqm_score.value"] = f3(best.first);
      }
    }
    if (!rows_.empty() && rows_.front().x->file.summary.optimum_cost)
      v["optimum"] = significant(*rows_.front().x->file.summary.optimum_cost, 10);
    for (const auto& o : optima_) {
      const double noise = o.config.at("plant").value("noise_level", 0.0);
      v[task_id(noise) + ".optimum_mean"] = f2(mean(std::vector<double>(o.costs.begin(), o.costs.end())));
    }
    for (const auto& t : tuning_) {
      const std::string p = t.method + ".tuning.";
      const std::string key = t.x->name;
      v[p + key.substr(t.method.size() + 1)] = cost_text(interquartile_mean(t.finals));
      v[p + key.substr(t.method.size() + 1) + ".diverged"] = std::to_string(t.x->diverged);
    }
    // each tuned method's pick: its experiment and its diverged tuning repeats (the rule's first criterion)
    if (picks_)
      for (const auto& m : picks_->methods) {
        v[m.name + ".tuning.pick"] = m.pick.experiment;
        v[m.name + ".tuning.pick.diverged"] = std::to_string(m.pick.diverged);
      }
    return v;
  }

  void figure_md(std::ostringstream& md, bool rendered, const std::string& id, const std::string& title) {
    figures_ += rendered ? 1 : 0;
    md << figure_markdown(rendered, o_.output, o_.figures_dir, id, title);
  }

  // the tuned setting of a reported row: its value of each key the tuning sweep varied for it
  std::string setting(const Row& r) const {
    std::string s;
    for (const auto& k : tuned_keys(r.method)) {
      const Json& v = r.config.at(Json::json_pointer(k));
      s += (s.empty() ? "" : ", ") + key_dotted(k) + " = " + v.dump();
    }
    return s.empty() ? "defaults" : s;
  }
  std::vector<std::string> tuned_keys(const std::string& method) const {
    return report::tuned_keys(tuning_, method, picks_ ? &*picks_ : nullptr);
  }

  // "the paper's cart-pole", or the plant's name and registry description
  std::string plant_text(const Json& cfg) const {
    const std::string name = cfg.at("plant").at("name").get<std::string>();
    if (name == "cartpole") return "the paper's plant and protocol";
    for (const auto& p : plant_table())
      if (name == p.name) return "the plant `" + name + "` (" + p.description + ")";
    return "the plant `" + name + "`";
  }
  static std::string init_text(const Json& cfg) {
    const std::string kind = cfg.at("init").at("kind").get<std::string>();
    if (cfg.at("plant").at("name") == "cartpole" && kind == "random_stabilising")
      return "the paper's random stabilising initial controllers";
    if (kind == "zero") return "every repeat from the zero controller";
    if (kind == "random_stabilising")
      return "random stabilising initial controllers (`init.kind = random_stabilising`)";
    return "initial controllers of `init.kind = " + kind + "`";
  }

  // "10 episodes per update" when every experiment updates every 10 episodes, else the most
  // common count with the others by method: "10 episodes per update (fd-rprop, enac-gd: 20)"
  std::string per_update_text() const {
    std::map<int, std::vector<std::string>> by;
    for (const Row& r : rows_) {
      // what the method ran per update or generation (the registry's count: a CMA-ES generation
      // of lambda candidates, with its re-evaluations), not the protocol's key alone
      auto& v = by[episodes_per_update(r.x->file.config, r.x->file.layout)];
      if (std::find(v.begin(), v.end(), r.method) == v.end()) v.push_back(r.method);
    }
    auto main = by.begin();
    for (auto it = by.begin(); it != by.end(); ++it)
      if (it->second.size() > main->second.size()) main = it;
    std::string s = std::to_string(main->first), others;
    for (const auto& [n, methods] : by) {
      if (n == main->first) continue;
      std::string names;
      for (const auto& m : methods) names += (names.empty() ? "" : ", ") + m;
      others += (others.empty() ? "" : "; ") + names + ": " + std::to_string(n);
    }
    return s + " episodes per update" + (others.empty() ? "" : " (" + others + ")");
  }

  void header(std::ostringstream& md) const {
    const Json& ctx = index_.at("context");
    const Json& cfg = rows_.front().config;
    const Json& p = cfg.at("protocol");
    const std::string per_update = per_update_text();
    md << "# " << (o_.title.empty() ? "Beyond the paper: today's policy search on the paper's cart-pole" : o_.title)
       << "\n\n"
       << "<!-- generated by `pgbench report --beyond`; do not edit by hand -->\n\n"
       << "Every method on " << plant_text(cfg) << ": " << p.at("repeats").get<int>() << " repeats x "
       << p.at("episodes").get<int>() << " training episodes of " << p.at("train_steps").get<int>() << " steps, "
       << per_update << ", a test of " << p.at("test_episodes").get<int>() << " x " << p.at("test_steps").get<int>()
       << " steps every " << p.at("eval_every").get<int>() << " episodes, " << init_text(cfg) << ". All "
       << "methods share the root seed " << p.at("seed").get<std::uint64_t>()
       << ", so repeat k of every method starts from the same controller and is tested on the same starts (paired). "
       << (cfg.at("plant").at("name") == "cartpole"
               ? "Each new method runs at the setting its tuning sweep chose (see [Tuning](#tuning)); the paper's "
                 "methods run at the paper's settings"
               : "Each method runs at the setting its tuning sweep chose (see [Tuning](#tuning))")
       << ". Regenerate this page, with its figures, with\n\n```sh\n"
       << o_.command << "\n```\n\n"
       << "The sweep of " << rows_.size() << " experiments took " << f1(ctx.at("wall_time_s").get<double>() / 60.0)
       << " minutes on " << ctx.at("threads").get<int>() << (ctx.at("threads").get<int>() == 1 ? " thread" : " threads")
       << (ctx.at("threads").get<int>() == 1 ? " (for a sweep run in parts or merged: the sum of its jobs' wall times)"
                                             : "")
       << " (host `" << ctx.at("host").get<std::string>() << "`, " << ctx.at("date").get<std::string>() << ", pgbench "
       << ctx.at("pgbench_version").get<std::string>() << ", commit `" << ctx.at("git_commit").get<std::string>()
       << "`). Costs are the "
       << (cfg.at("plant").at("name") == "lqr"
               ? "LQR's cumulated test cost, negated (higher is better)"
               : "paper's cumulated test cost (higher is better, 0 is the best possible)")
       << ".\n\n";
  }

  void aggregates(std::ostringstream& md) const {
    const bool pooled = tasks_.size() > 1;
    md << "## Aggregates"
       << (pooled ? " over " + (tasks_.size() == 2 ? std::string("both") : std::to_string(tasks_.size())) + " tasks"
                  : std::string())
       << "\n\n";
    if (!scored()) {
      md << "*A score normalised by the optimum needs the best linear controller of every task (`--optimum`, or a "
            "plant with an exact optimum); without one there is no aggregate.*\n\n";
      return;
    }
    std::size_t runs = 0;
    std::string left_out;
    for (const auto& r : rows_)
      if (r.scores && scored(r.method)) runs += r.scores->per_repeat.size();
    for (const auto& m : methods_)
      if (!scored(m)) left_out += (left_out.empty() ? "" : ", ") + m;
    md << "In the style of rliable (Agarwal et al., NeurIPS 2021), from the per-repeat results"
       << (pooled ? " of every task" : "")
       << ". Each repeat's final controller gets the score s = (R - R0)/(R* - R0), with R its test return, R0 that "
          "of the repeat's initial controller and R* that of the best linear controller for the same test (see [the "
          "previous section](#distance-from-the-best-linear-controller)): 1 is optimal, 0 no better than the initial "
          "controller"
       << (pooled ? ", whatever the task's cost scale or noise, so that tasks pool" : "")
       << ". A diverged run counts as its task's worst score over every run of every method (at most 0), never as "
          "missing ("
       << diverged_runs() << " of " << runs << " runs diverged)."
       << (unscored_runs() > 0 ? " " + std::to_string(unscored_runs()) +
                                     " repeats are left out: their initial controller's sampled test return is "
                                     "already at or above the optimum's, so no scale normalises them."
                               : std::string())
       << " Then the interquartile mean (IQM: the mean of the "
       << "middle 50% of the " << (pooled ? "pooled " : "")
       << "repeats) and the mean of s, and the probability of improvement P(X > Y): the chance that a repeat of the "
          "method scores higher than a repeat of "
       << o_.baseline
       << (pooled ? " on the same task (Mann-Whitney, ties counted one half, averaged over tasks)"
                  : " (Mann-Whitney, ties counted one half)")
       << ". Brackets: 95% "
       << (pooled ? "stratified bootstrap intervals (" + std::to_string(kResamples) +
                        " resamples, repeats resampled within each task)"
                  : "bootstrap intervals (" + std::to_string(kResamples) + " resamples of the repeats)")
       << "."
       << (left_out.empty() ? std::string()
                            : " Left out, for want of a score on every task (no optimum of its controller's kind): " +
                                  left_out + ".")
       << "\n\n"
       << "| method | IQM score | 95% CI | mean score | P(better than " << o_.baseline << ") | 95% CI |\n"
       << "|---|---:|---:|---:|---:|---:|\n";
    const bool base_scored = scored(o_.baseline);
    const TaskScores base = base_scored ? scores(o_.baseline) : TaskScores{};
    for (const auto& m : methods_) {
      if (!scored(m)) continue;
      const TaskScores fin = scores(m);
      std::vector<double> all;
      for (const auto& t : fin) all.insert(all.end(), t.begin(), t.end());
      md << "| " << m << " | " << f3(interquartile_mean(fin)) << " | "
         << ci_text(iqm_stratified_bootstrap_ci(fin, 0.95, kResamples, kSeed), f3) << " | " << f3(mean(all)) << " | ";
      if (base_scored && m != o_.baseline)
        md << f2(probability_of_improvement(fin, base)) << " | "
           << ci_text(probability_of_improvement_ci(fin, base, 0.95, kResamples, kSeed), f2) << " |\n";
      else
        md << " | |\n";
    }
    md << "\n";
  }

  void task_table(std::ostringstream& md, double task) const {
    bool any_gap = false;
    for (const auto& r : rows_) any_gap = any_gap || (r.noise == task && r.gaps);
    md << "## The " << this->task(task) << "\n\n"
       << "Columns as in the reproduction: the first evaluation at which the mean test cost over repeats reaches "
          "the level (\"-\": never), the best and the final value of the mean curve; then the IQM of the repeats' "
          "final test costs and P(final better than "
       << o_.baseline << ") on this task alone"
       << (any_gap ? "; and the IQM of the repeats' optimality gaps and of their scores normalised by the optimum "
                     "(see [the next section](#distance-from-the-best-linear-controller) and [the aggregates]"
                     "(#aggregates" +
                         std::string(tasks_.size() > 1
                                         ? "-over-" + std::string(tasks_.size() == 2 ? "both" : "") +
                                               (tasks_.size() == 2 ? "" : std::to_string(tasks_.size())) + "-tasks"
                                         : "") +
                         "))"
                   : "")
       << ".\n\n"
       << "| method | setting | initial |";
    for (const auto& l : levels_) md << " " << level_header(l.name) << " |";
    md << " best | final | IQM final | 95% CI | P(> " << o_.baseline << ") |"
       << (any_gap ? " IQM gap | IQM score |" : "") << " diverged |\n|---|---|---:|";
    for (std::size_t i = 0; i < levels_.size(); ++i) md << "---:|";
    md << "---:|---:|---:|---:|---:|" << (any_gap ? "---:|---:|" : "") << "---:|\n";
    const Row* base = find(o_.baseline, task);
    for (const auto& m : methods_) {
      const Row* r = find(m, task);
      if (!r) continue;
      const Experiment& x = *r->x;
      const TaskScores fin{r->finals};
      md << "| " << m << " (`" << x.name << "`) | " << setting(*r) << " | " << cost_text(x.initial) << " |";
      for (const auto& l : levels_) md << " " << episodes_text(x.reach(l.value)) << " |";
      md << " " << cost_text(x.best) << " | " << cost_text(x.final_cost) << " | " << cost_text(interquartile_mean(fin))
         << " | " << ci_text(iqm_stratified_bootstrap_ci(fin, 0.95, kResamples, kSeed), cost_text) << " | "
         << (base && m != o_.baseline ? f2(probability_of_improvement(fin, TaskScores{base->finals})) : "") << " |";
      if (any_gap)
        md << " " << (r->gaps ? gap_iqm(*r) : "") << " | " << (r->scores ? f3(interquartile_mean(task_scores(*r))) : "")
           << " |";
      md << " " << x.diverged << "/" << x.repeats << " |\n";
    }
    md << "\n";
  }
  static std::string gap_iqm(const Row& r) {
    const auto& g = r.gaps->per_repeat;
    return g.empty() ? "-" : gap_text(interquartile_mean(g));
  }

  // Every method's distance from the best linear controller of its task, per repeat (paired:
  // the optimum of repeat k is that of repeat k's test set).
  void optimality(std::ostringstream& md) const {
    bool any = false;
    for (const auto& r : rows_) any = any || r.gaps;
    if (!any) return;
    md << "## Distance from the best linear controller\n\n"
       << "The optimality gap of a repeat is (J_best - J_learned)/|J_best|, with J_learned the test cost of its "
          "final controller and J_best that of the best linear controller for the same test (0: optimal; 0.1: 10% "
          "more cost than the optimum). ";
    bool exact = false;
    for (const auto& r : rows_) exact = exact || (r.gaps && r.gaps->source == "exact J(K)");
    if (exact) {
      const Json& s = rows_.front().x->file.doc.at("summary");
      md << "On this plant both are exact: J(K) is the closed-form expected cost of the static gain over the test "
            "horizon, and J_best = "
         << (s.contains("optimum_cost") ? significant(s.at("optimum_cost").get<double>(), 10) : std::string("?"))
         << " is its minimum over all static gains (`pgbench optimum`), so the gap does not depend on the test "
            "set's sampled episodes. ";
    }
    for (const auto& o : optima_) {
      std::vector<double> c(o.costs.begin(), o.costs.end());
      md << "`" << std::filesystem::path(o.file).filename().string() << "`: the best test cost found "
         << (o.exact ? "(exact)" : "by `pgbench optimum` on each repeat's own test set (" + o.budget + ")") << ", mean "
         << f2(mean(c)) << " over " << c.size() << " repeats. ";
    }
    md << "A negative gap is a learned controller better than the search found. A diverged run counts with the "
          "worst gap there is: inf where the gap is exact J(K) (an aggregate it reaches is inf), that of the worst "
          "test cost otherwise; the last column says how many runs diverged.\n\n"
       << "| method | task | IQM gap | 95% CI | mean gap | median | best repeat | worst repeat | source | "
          "diverged |\n"
       << "|---|---|---:|---:|---:|---:|---:|---:|---|---:|\n";
    for (const double t : tasks_)
      for (const auto& m : methods_) {
        const Row* r = find(m, t);
        if (!r || !r->gaps) continue;
        std::vector<double> g = r->gaps->per_repeat;
        if (g.empty()) {
          md << "| " << m << " | " << task(t) << " | - | | | | | | " << r->gaps->source << " | " << r->x->diverged
             << "/" << r->x->repeats << " |\n";
          continue;
        }
        std::sort(g.begin(), g.end());
        const double med = g.size() % 2 ? g[g.size() / 2] : 0.5 * (g[g.size() / 2 - 1] + g[g.size() / 2]);
        md << "| " << m << " | " << task(t) << " | " << gap_text(interquartile_mean(g)) << " | "
           << ci_text(iqm_stratified_bootstrap_ci(TaskScores{g}, 0.95, kResamples, kSeed), gap_text) << " | "
           << gap_text(mean(g)) << " | " << gap_text(med) << " | " << gap_text(g.front()) << " | " << gap_text(g.back())
           << " | " << r->gaps->source << " | " << r->x->diverged << "/" << r->x->repeats << " |\n";
      }
    md << "\n";
  }

  void profile(std::ostringstream& md) {
    if (!scored()) return;
    const double lo = -0.5, hi = 1.0;
    const std::vector<double> taus = profile_thresholds(lo, hi, 301);
    std::vector<Series> series;
    for (const auto& m : methods_) {
      if (!scored(m)) continue;
      series.push_back({m, taus, performance_profile(scores(m), taus)});
    }
    md << "## Performance profile\n\n"
       << "The fraction of repeats whose score s = (R - R0)/(R* - R0) exceeds tau, against tau from " << f1(lo)
       << " to " << f1(hi)
       << " (rliable's run-score distribution: per task, then averaged over the tasks; a diverged run at its task's "
          "worst score). A curve above another is better at every threshold; the area under a curve, less "
       << f1(-lo) << ", is the mean of the scores clipped to [" << f1(lo) << ", " << f1(hi) << "].\n\n";
    figure_md(md,
              lines_figure(o_.figures_dir, o_.figure_prefix + "-profile", "Performance profile of the final score",
                           "tau (score normalised by the optimum, (R - R0)/(R* - R0))", "fraction of repeats above tau",
                           series, o_.render),
              o_.figure_prefix + "-profile", "Performance profile");
  }

  void curves(std::ostringstream& md) {
    md << "## Learning curves\n\nMean test cost over repeats with its 95% bootstrap band.\n\n";
    for (const double t : tasks_) {
      std::vector<const Experiment*> xs;
      for (const auto& m : methods_)
        if (const Row* r = find(m, t)) xs.push_back(r->x);
      const std::string id = o_.figure_prefix + (t > 0.0 ? "-curves-noisy" : "-curves");
      const std::string title = "Every method on the " + task(t);
      md << "### " << title << "\n\n";
      figure_md(md, curve_figure(o_.figures_dir, id, title, xs, false, o_.render, true), id, title);
    }
  }

  void tuning(std::ostringstream& md) const {
    TuningInputs in;
    in.rows = &tuning_;
    in.task = task(0.0);
    in.paper_plant = rows_.front().config.at("plant").at("name") == "cartpole";
    in.reported = [this](const std::string& method) { return find(method, 0.0); };
    in.picks = picks_;
    tuning_section(md, in);
  }

  BeyondOptions o_;
  Json index_, tuning_index_;
  std::vector<Level> levels_;  // the task tables' level columns
  Experiments ex_, tuning_ex_;
  std::vector<Row> rows_, tuning_;
  std::vector<std::string> methods_;
  std::vector<double> tasks_;
  std::vector<Optimum> optima_;
  std::optional<TunePicks> picks_;
  int figures_ = 0;
};

}  // namespace

int write_beyond_report(const BeyondOptions& o) {
  check_writable(o.output);
  return Beyond(o).run();
}

}  // namespace pgbench
