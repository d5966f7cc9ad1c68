#include "report/beyond_tuning.hpp"

#include <algorithm>
#include <climits>
#include <map>
#include <set>

#include "core/config_key.hpp"
#include "report/experiments.hpp"
#include "stats/aggregate.hpp"

namespace pgbench::report {
namespace {

std::vector<const Row*> group_of(const std::vector<Row>& tuning, const std::string& method) {
  std::vector<const Row*> g;
  for (const auto& t : tuning)
    if (t.method == method) g.push_back(&t);
  return g;
}

// "five values" when every method's grid has five, else "3 to 5 values"
std::string grid_sizes_text(const std::vector<Row>& tuning) {
  std::map<std::string, int> n;
  for (const auto& t : tuning) ++n[t.method];
  int lo = INT_MAX, hi = 0;
  for (const auto& [m, k] : n) {
    lo = std::min(lo, k);
    hi = std::max(hi, k);
  }
  static const char* const kWords[] = {"no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine"};
  const auto word = [](int k) { return k < 10 ? std::string(kWords[k]) : std::to_string(k); };
  return lo == hi ? word(lo) + " values" : std::to_string(lo) + " to " + std::to_string(hi) + " values";
}

const TunePicks::Method* picks_of(const TuningInputs& in, const std::string& method) {
  if (!in.picks) return nullptr;
  for (const auto& m : in.picks->methods)
    if (m.name == method) return &m;
  return nullptr;
}

// where a key's grid ended: "0.1 to 10, extended 1 step down; interior"
std::string grid_text(const TuneKey& k) {
  std::string s = "`" + k.key + "` from " + format_double(k.values.front()) + " to " + format_double(k.values.back());
  if (k.extended_low > 0 || k.extended_high > 0) {
    std::string ext;
    if (k.extended_low > 0)
      ext += std::to_string(k.extended_low) + (k.extended_low == 1 ? " step" : " steps") + " down";
    if (k.extended_high > 0)
      ext += (ext.empty() ? "" : " and ") + std::to_string(k.extended_high) +
             (k.extended_high == 1 ? " step" : " steps") + " up";
    s += " (extended " + ext + ")";
  }
  switch (k.edge) {
    case KeyEdge::kInterior:
      return s + ", pick interior";
    case KeyEdge::kBound:
      return s + ", **pick at the edge: stopped at the bound " + format_double(k.lo) + " .. " + format_double(k.hi) +
             "**";
    case KeyEdge::kCap:
      return s + ", **pick at the edge after the most extensions allowed**";
  }
  return s;
}

// each method's tuning budget, and its expected best score as a function of the configurations
// tried (Dodge et al. 2019), so that a method that wins by more tries shows
void budgets(std::ostringstream& md, const TuningInputs& in) {
  const auto& tuning = *in.rows;
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> iqms;
  std::map<std::string, long long> episodes;
  for (const auto& t : tuning) {
    if (!iqms.contains(t.method)) order.push_back(t.method);
    iqms[t.method].push_back(interquartile_mean(t.finals));
    const Json& p = t.config.at("protocol");
    episodes[t.method] += static_cast<long long>(p.at("repeats").get<int>()) * p.at("episodes").get<long long>();
  }
  std::size_t most = 0;
  for (const auto& [m, v] : iqms) most = std::max(most, v.size());
  std::set<long long> totals;
  for (const auto& [m, e] : episodes) totals.insert(e);
  md << "**Budgets and expected best.** "
     << (totals.size() == 1 ? "Every method's tuning ran " + episodes_text(static_cast<int>(*totals.begin())) +
                                  " training episodes (its configurations x repeats x episodes)"
                            : std::string("The methods' tuning budgets differ (the table's second column)"))
     << ". The expected best IQM final test cost of n configurations drawn at random from those tried (Dodge, "
        "Gururangan, Card, Schwartz & Smith 2019, expected validation performance), for n = 1 (the mean over the "
        "grid) to "
     << most
     << ": a method whose column rises late won by its number of tries, one that is high at n = 1 is robust to "
        "its setting.\n\n"
     << "| method | configurations | training episodes |";
  for (std::size_t n = 1; n <= most; ++n) md << " n = " << n << " |";
  md << "\n|---|---:|---:|";
  for (std::size_t n = 1; n <= most; ++n) md << "---:|";
  md << "\n";
  for (const auto& m : order) {
    const auto& v = iqms.at(m);
    const auto e = expected_best_of(v, static_cast<int>(v.size()));
    std::string configs = std::to_string(v.size());
    if (const auto* pm = picks_of(in, m); pm && static_cast<int>(v.size()) > in.picks->configurations)
      configs = std::to_string(in.picks->configurations) + " + " +
                std::to_string(static_cast<int>(v.size()) - in.picks->configurations) + " extension";
    md << "| " << m << " | " << configs << " | " << episodes_text(static_cast<int>(episodes.at(m))) << " |";
    for (std::size_t n = 1; n <= most; ++n) md << " " << (n <= e.size() ? cost_text(e[n - 1]) : "") << " |";
    md << "\n";
  }
  md << "\n";
}

}  // namespace

std::vector<std::string> tuned_keys(const std::vector<Row>& tuning, const std::string& method, const TunePicks* picks) {
  const auto group = group_of(tuning, method);
  if (group.size() < 2) return {};
  if (picks)
    for (const auto& m : picks->methods)
      if (m.name == method) {
        std::vector<std::string> keys;
        for (const auto& k : m.keys) keys.push_back(key_pointer(k.key));
        return keys;
      }
  auto keys = differing_keys(group);
  keys.erase(std::remove_if(keys.begin(), keys.end(), [](const std::string& k) { return k == "/plant/noise_level"; }),
             keys.end());
  return keys;
}

void tuning_section(std::ostringstream& md, const TuningInputs& in) {
  md << "## Tuning\n\n";
  const auto& tuning = *in.rows;
  if (tuning.empty()) {
    md << "*No tuning sweep was given.*\n\n";
    return;
  }
  const Json& p = tuning.front().config.at("protocol");
  const std::string who = in.paper_plant ? "Each new method" : "Each method";
  const std::string protocol = "on the " + in.task + ", with " + std::to_string(p.at("repeats").get<int>()) +
                               " repeats of the same protocol under the root seed " +
                               std::to_string(p.at("seed").get<std::uint64_t>()) +
                               " (not the reporting seed, so the reported runs never saw the tuning's starts, initial "
                               "controllers or noise)";
  if (in.picks)
    md << who << " was tuned by `pgbench tune` over at most three of its main keys (named in "
       << "[methods.md](methods.md#tuned-keys)), on a log grid of the same " << in.picks->configurations
       << " configurations for every method, " << protocol
       << ". **The rule:** the configuration with the fewest diverged tuning repeats and, among those, the highest "
          "interquartile mean of the final test cost over the tuning repeats (ties: the first in grid order); the IQM "
          "alone would not see a step size that diverges in a quarter of the repeats. A pick at an edge of a key's "
          "grid extended that key by one "
          "step of its own log grid, round after round, until the pick was interior, the key's bound was reached or "
       << in.picks->max_extensions
       << " steps had been added on that side; the extensions are extra configurations, counted in the budgets "
          "below. The chosen configuration is marked; the reported experiments use it on every task.\n\n";
  else
    md << who << "'s main step size or exploration scale was tuned on a log grid of " << grid_sizes_text(tuning) << ", "
       << protocol
       << ". **The rule:** the value with the fewest diverged tuning repeats and, among those, the highest "
          "interquartile mean of the final test cost over the tuning repeats (ties: the first in grid order). The "
          "chosen value is marked; the reported experiments use it on "
          "every task.\n\n";
  std::vector<std::string> seen;
  for (const auto& t : tuning) {
    if (std::find(seen.begin(), seen.end(), t.method) != seen.end()) continue;
    seen.push_back(t.method);
    const auto keys = tuned_keys(tuning, t.method, in.picks ? &*in.picks : nullptr);
    const auto group = group_of(tuning, t.method);
    // the rule of pgbench tune (stats/aggregate.hpp): fewest diverged repeats, then the highest IQM
    const auto score = [&](std::size_t i) { return tuning_score(group[i]->finals, group[i]->x->diverged); };
    std::size_t pick = 0;
    for (std::size_t i = 1; i < group.size(); ++i)
      if (ranks_above(score(i), score(pick))) pick = i;
    std::string names;
    for (const auto& k : keys) names += (names.empty() ? "" : "`, `") + key_dotted(k);
    md << "**" << t.method << "**, `" << (keys.empty() ? std::string("(none)") : names) << "`:";
    for (std::size_t i = 0; i < group.size(); ++i) {
      std::string values;
      for (const auto& k : keys)
        values += (values.empty() ? "" : ", ") + group[i]->config.at(Json::json_pointer(k)).dump();
      if (keys.size() > 1) values = "(" + values + ")";
      const int diverged = group[i]->x->diverged;
      const std::string cell =
          (keys.empty() ? std::string("-") : values) + " → " + cost_text(score(i).iqm_final) +
          (diverged > 0 ? " (" + std::to_string(diverged) + "/" + std::to_string(group[i]->x->repeats) + " diverged)"
                        : std::string());
      md << (i ? "," : "") << " " << (i == pick ? "**" + cell + "**" : cell);
    }
    // the reported experiments must use the pick, in every tuned key
    if (const Row* r = in.reported(t.method); r && !keys.empty()) {
      bool same = true;
      for (const auto& k : keys)
        same = same && r->config.at(Json::json_pointer(k)) == group[pick]->config.at(Json::json_pointer(k));
      md << (same ? " (reported at the pick)" : " (**the reported experiment does not use the pick**)");
    }
    md << ".";
    if (const auto* pm = picks_of(in, t.method)) {
      std::string grids;
      for (const auto& k : pm->keys) grids += (grids.empty() ? "" : "; ") + grid_text(k);
      md << " Grids: " << grids << ".";
    }
    md << "\n\n";
  }
  budgets(md, in);
}

}  // namespace pgbench::report
