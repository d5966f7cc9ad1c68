#include "report/paper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plant/cart_pole.hpp"

namespace pgbench::report {
namespace {

// Which reading matches the paper: each GD row as printed and with the step_mean scaling.
struct Pair {
  const char* label;
  const char* printed;
  const char* matched;
  const char* paper_exp;
};
const Pair kReadingPairs[] = {
    {"VPG-GD, baseline, α = 0.02", "table2-vpg-gd-0.02", "table2-vpg-gd-0.02-matched", "table2-vpg-gd-0.02"},
    {"VPG-GD, baseline, α = 0.2", "table2-vpg-gd-0.2", "table2-vpg-gd-0.2-matched", "table2-vpg-gd-0.2"},
    {"VPG-GD, baseline, α = 2.0", "table2-vpg-gd-2.0", "table2-vpg-gd-2.0-matched", "table2-vpg-gd-2.0"},
    {"VPG-GD, no baseline, α = 0.003", "table2-vpg-gd-nobaseline-0.003", "table2-vpg-gd-nobaseline-0.003-matched",
     "table2-vpg-gd-nobaseline-0.003"},
    {"VPG-GD, no baseline, α = 0.03", "table2-vpg-gd-nobaseline-0.03", "table2-vpg-gd-nobaseline-0.03-matched",
     "table2-vpg-gd-nobaseline-0.03"},
    {"VPG-GD, no baseline, α = 0.3", "table2-vpg-gd-nobaseline-0.3", "table2-vpg-gd-nobaseline-0.3-matched",
     "table2-vpg-gd-nobaseline-0.3"},
    {"FD-GD, α = 0.01", "table1-fd-gd-0.01", "question-fd-gd-0.01-step-mean", "table1-fd-gd-0.01"},
    {"NG-GD, α = 0.1", "table3-enac-gd-0.1", "question-enac-gd-0.1-step-mean", "table3-enac-gd-0.1"},
};

// The paper's first level, the cart-pole's own (-120): its findings and the scaling table are
// about the episodes to it.
double level() { return cart_pole_levels().front().value; }
std::string level_name() { return cart_pole_levels().front().name; }

class PaperChecks {
 public:
  PaperChecks(const Experiments& ex, const Json& paper) : ex_(ex), paper_(paper) {}

  // --- the paper's findings, checked -----------------------------------------------------------
  static double reach_or_inf(const Experiment* x, double level) {
    if (!x) return INFINITY;
    const auto r = x->reach(level);
    return r ? static_cast<double>(*r) : std::numeric_limits<double>::infinity();
  }
  static std::string ep(double v) { return std::isfinite(v) ? episodes_text(static_cast<int>(v)) : "never"; }
  // A finding whose experiments did not all run gives its rule alone: "Ours: ..." would quote
  // numbers of experiments that are not there.
  void verdict(std::ostringstream& md, const std::string& claim, bool ok, const std::string& evidence, bool ran) const {
    const auto ours = evidence.find(" Ours:");
    md << "- **" << claim << "** "
       << (!ran ? "*Not run.*"
           : ok ? "*Reproduced.*"
                : "*Not reproduced.*")
       << " " << (ran || ours == std::string::npos ? evidence : evidence.substr(0, ours)) << "\n";
  }

  void findings(std::ostringstream& md) const {
    md << "## The paper's findings, checked\n\nEach verdict below is computed from the numbers above by a fixed rule "
          "(stated with it), so a rerun that changes a number can change a verdict.\n\n";
    auto X = [this](const char* n) { return find(n); };
    // 1. Rprop speeds FD and VPG up
    {
      const double fd_gd =
          std::min({reach_or_inf(X("table1-fd-gd-0.01"), level()), reach_or_inf(X("table1-fd-gd-0.001"), level()),
                    reach_or_inf(X("table1-fd-gd-0.0001"), level()), reach_or_inf(X("table1-fd-gd-0.00001"), level())});
      const double fd_rp = reach_or_inf(X("table1-fd-rprop"), level());
      verdict(md, "Rprop speeds FD up, with its standard parameters.", fd_rp < fd_gd,
              "Rule: FD-Rprop reaches " + level_name() + " before the best FD-GD row. Ours: FD-Rprop " + ep(fd_rp) +
                  " episodes, best FD-GD " + ep(fd_gd) +
                  "; FD-GD at the paper's tuned alpha = 0.001: " + ep(reach_or_inf(X("table1-fd-gd-0.001"), level())) +
                  " (paper: 7,450 against 12,300 at alpha = 0.001).",
              X("table1-fd-rprop") && X("table1-fd-gd-0.01") && X("table1-fd-gd-0.001") && X("table1-fd-gd-0.0001") &&
                  X("table1-fd-gd-0.00001"));
      double vpg_gd = INFINITY, vpg_gd_m = INFINITY;
      for (const char* n : {"table2-vpg-gd-0.02", "table2-vpg-gd-0.2", "table2-vpg-gd-2.0"})
        vpg_gd = std::min(vpg_gd, reach_or_inf(X(n), level()));
      for (const char* n : {"table2-vpg-gd-0.02-matched", "table2-vpg-gd-0.2-matched", "table2-vpg-gd-2.0-matched"})
        vpg_gd_m = std::min(vpg_gd_m, reach_or_inf(X(n), level()));
      const double vpg_rp = reach_or_inf(X("table2-vpg-rprop"), level());
      verdict(md, "Rprop speeds VPG up, with its standard parameters.", vpg_rp < std::min(vpg_gd, vpg_gd_m),
              "Rule: VPG-Rprop reaches " + level_name() +
                  " before every VPG-GD row, as printed and matched. Ours: VPG-Rprop " + ep(vpg_rp) + ", best VPG-GD " +
                  ep(vpg_gd) + " as printed and " + ep(vpg_gd_m) +
                  " matched; matched VPG-GD at the paper's tuned alpha = 0.2: " +
                  ep(reach_or_inf(X("table2-vpg-gd-0.2-matched"), level())) +
                  " (paper: 450 against 1,200 at alpha = 0.2).",
              X("table2-vpg-rprop") && X("table2-vpg-gd-0.2") && X("table2-vpg-gd-0.2-matched"));
    }
    // 2. no baseline
    {
      double with = -INFINITY, without = -INFINITY;
      for (const char* n : {"table2-vpg-gd-0.02-matched", "table2-vpg-gd-0.2-matched", "table2-vpg-gd-2.0-matched"})
        if (X(n)) with = std::max(with, X(n)->best);
      for (const char* n : {"table2-vpg-gd-nobaseline-0.003-matched", "table2-vpg-gd-nobaseline-0.03-matched",
                            "table2-vpg-gd-nobaseline-0.3-matched"})
        if (X(n)) without = std::max(without, X(n)->best);
      verdict(md, "VPG-GD without a baseline is much worse.", without < with - 10.0,
              "Rule: with the matched scaling, the best value of the best no-baseline VPG-GD row is more than 10 below "
              "that of the best row with the baseline. Ours: " +
                  f1(without) + " against " + f1(with) + " (paper: -102.4 against -75.8).",
              std::isfinite(with) && std::isfinite(without));
      const Experiment* r = X("table2-vpg-rprop-nobaseline");
      verdict(md, "VPG-Rprop without a baseline does not learn.", r && r->best < r->initial + 20.0,
              r ? "Rule: its best mean cost is within 20 of the initial one. Ours: from " + f1(r->initial) +
                      " to a best of " + f1(r->best) + " (paper: -245.7, no improvement)."
                : "",
              r != nullptr);
    }
    // 3. NG reaches the best final controllers
    {
      std::string best_name;
      double best = -INFINITY;
      for (const auto& t : paper_.at("tables")) {
        const std::string id = t.at("id").get<std::string>();
        if (id != "table1" && id != "table2" && id != "table3") continue;
        for (const auto& row : t.at("rows"))
          if (const Experiment* x = find(row.at("experiment").get<std::string>()))
            if (x->best > best) {
              best = x->best;
              best_name = x->name;
            }
      }
      verdict(md, "NG reaches the best controllers.", best_name.find("enac") != std::string::npos,
              "Rule: the best 'best' of Tables I-III is an NG row. Ours: " + best_name + " with " + f1(best) +
                  " (paper: NG-GD, alpha = 0.01, with -55.0).",
              !best_name.empty());
    }
    // 4. NG-GD falls with the force limit, improves without
    {
      const Experiment* c = X("table3-enac-gd-0.01");
      const Experiment* u = X("figure5-enac-gd-unbounded");
      const bool ok =
          c && u && c->final_cost < c->best - 5.0 && u->final_cost > u->best - 5.0 && u->final_cost > c->final_cost;
      verdict(md, "NG-GD's performance falls after a while because of the force limit, and keeps improving without it.",
              ok,
              c && u ? "Rule: with the limit the final mean is more than 5 below the best; without it the final mean "
                       "is within 5 "
                       "of the best and above the clipped run's. Ours: clipped best " +
                           f1(c->best) + " at episode " + episodes_text(c->best_episode) + ", final " +
                           f1(c->final_cost) + "; unbounded best " + f1(u->best) + " at episode " +
                           episodes_text(u->best_episode) + ", final " + f1(u->final_cost) + "."
                     : "",
              c && u);
    }
    // 5. noisy plant
    {
      std::string ev;
      bool all = true, any = false;
      // VPG-GD in its matched reading, as in the findings above (as printed it diverges, see Table IV)
      for (const char* n : {"table4-fd-gd", "table4-fd-rprop", "table4-vpg-gd-matched", "table4-vpg-rprop",
                            "table4-enac-gd", "table4-enac-rprop"}) {
        const Experiment* x = X(n);
        if (!x) continue;
        any = true;
        all = all && x->best > x->initial + 10.0;
        ev += std::string(ev.empty() ? "" : "; ") + n + " " + f1(x->initial) + " to " + f1(x->best);
      }
      const bool complete =
          ev.find("table4-enac-rprop") != std::string::npos && ev.find("table4-fd-gd") != std::string::npos;
      verdict(md, "On the noisy plant all methods improve on the initial controllers.", all && any,
              "Rule: every row's best is more than 10 above its initial cost. Ours: " + ev +
                  " (paper: initial -809.7; bests from -758.0 to -528.2).",
              any && complete);
    }
    // 6. zero gains
    for (const char* tag : {"zero", "uniform50"}) {
      const std::string t = tag;
      const Experiment* fd = find("table5-" + t + "-fd-rprop");
      std::string ev;
      bool others_fail = true, any_other = false;
      for (const char* m : {"fd-gd", "vpg-gd", "vpg-rprop", "enac-gd", "enac-rprop"}) {
        const Experiment* x = find("table5-" + t + "-" + m);
        if (!x) continue;
        any_other = true;
        others_fail = others_fail && x->best < -400.0;
        ev += std::string("; ") + m + " best " + f1(x->best);
      }
      const bool ok = fd && fd->best > -400.0 && others_fail && any_other;
      verdict(md,
              t == "zero" ? "Only FD-Rprop learns from zero initial gains."
                          : "Only FD-Rprop learns from random initial gains in [-50, 50].",
              ok,
              fd ? "Rule: a method 'learns' when its best mean cost rises above -400, which needs a controller that "
                   "reaches and holds the target for part of the test (one that only balances scores -500). Ours: "
                   "FD-Rprop (delta_max 50, Delta_min 0.1) from " +
                       f1(fd->initial) + " to a best of " + f1(fd->best) + ev + "."
                 : "",
              fd != nullptr && any_other);
    }
    md << "\n";
  }

  void readings(std::ostringstream& md) const {
    if (std::none_of(std::begin(kReadingPairs), std::end(kReadingPairs),
                     [this](const Pair& p) { return find(p.printed) || find(p.matched); }))
      return;
    md << "## Which reading matches the paper\n\n"
       << "The paper's learning rates mean something only with its gradient's scale (docs/methods.md, "
          "*Gradient scaling*). For each GD row, the table gives the episodes to "
       << level_name()
       << " and the best value of the paper, "
          "of our run with the gradient as printed (`episode_mean`), and with it divided by N = 200 (`step_mean`).\n\n"
       << "| row | paper > " << level_name() << " | best | as printed > " << level_name() << " | best | step_mean > "
       << level_name()
       << " | best "
          "|\n|---|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& p : kReadingPairs) {
      if (!find(p.printed) && !find(p.matched)) continue;
      const Json* pr = paper_row(p.paper_exp);
      const Experiment* a = find(p.printed);
      const Experiment* b = find(p.matched);
      md << "| " << p.label << " | " << (pr ? paper_episodes(pr->at(level_name())) : "") << " | "
         << (pr && !pr->at("best").is_null() ? f1(pr->at("best").get<double>()) : "") << " | "
         << (a ? episodes_text(a->reach(level())) : "not run") << " | " << (a ? f1(a->best) : "") << " | "
         << (b ? episodes_text(b->reach(level())) : "not run") << " | " << (b ? f1(b->best) : "") << " |\n";
    }
    md << "\n";
  }

  const Json* paper_row(const std::string& exp) const {
    for (const auto& t : paper_.at("tables"))
      for (const auto& r : t.at("rows"))
        if (r.at("experiment") == exp) return &r.at("paper");
    return nullptr;
  }

 private:
  const Experiment* find(const std::string& name) const {
    const auto it = ex_.find(name);
    return it == ex_.end() ? nullptr : &it->second;
  }

  const Experiments& ex_;
  const Json& paper_;
};

}  // namespace

void paper_findings(std::ostringstream& md, const Experiments& ex, const Json& paper) {
  PaperChecks(ex, paper).findings(md);
}
void paper_readings(std::ostringstream& md, const Experiments& ex, const Json& paper) {
  PaperChecks(ex, paper).readings(md);
}

std::vector<std::string> reading_experiments() {
  std::vector<std::string> out;
  for (const auto& p : kReadingPairs) out.insert(out.end(), {p.printed, p.matched});
  return out;
}

}  // namespace pgbench::report
