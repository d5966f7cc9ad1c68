// A sweep's outputs: per-experiment result files, index.json and the summary tables.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "core/file_kind.hpp"
#include "io/folder.hpp"
#include "io/gzip.hpp"
#include "io/output.hpp"
#include "io/results.hpp"
#include "registry/registry.hpp"
#include "sweep/sweep.hpp"

namespace pgbench {
namespace fs = std::filesystem;

namespace {
// the updater of summary.md: empty for a direct-search method, which has none
std::string updater_text(const Config& c) { return is_gradient_method(c) ? c.updater.name : ""; }
}  // namespace

std::vector<std::string> sweep_output_names(const SweepManifest& m) {
  std::vector<std::string> names;
  for (const auto& e : m.experiments) names.push_back(e.name + ".json");
  for (const char* f : {"summary.csv", kCurvesName, "summary.md", "index.json"}) names.emplace_back(f);
  return names;
}

ExperimentDigest digest_of(const TrainOutput& out) {
  ExperimentDigest d;
  d.summary = out.summary;
  d.final = out.curve.empty() ? std::nan("") : out.curve.back().mean;
  d.diverged = diverged_count(out);
  d.runs = out.runs.size();
  for (const auto& r : out.runs)
    if (!r.eval_costs.empty()) d.finals.push_back(r.eval_costs.back());
  return d;
}

std::vector<ExperimentDigest> digests_of(const std::vector<TrainOutput>& out) {
  std::vector<ExperimentDigest> d;
  for (const auto& o : out) d.push_back(digest_of(o));
  return d;
}

std::vector<ExperimentDigest> write_sweep_outputs(const fs::path& dir, const SweepManifest& m,
                                                  const ExperimentLoader& load, std::size_t batch,
                                                  const RunContext& ctx, const std::string& command) {
  FolderFiles folder(dir);
  const std::vector<std::string> names = sweep_output_names(m);
  const std::size_t n = m.experiments.size(), summary_csv = n, curves_csv = n + 1, summary_md = n + 2,
                    index_json = n + 3;
  FolderWriter files(folder, names, command);
  Json index = envelope(FileKind::kSweepIndex);
  index["context"] = context_json(ctx);
  index["sweep"] = m.sweep.empty() ? Json() : Json(m.sweep);  // null: the sweep came from --preset / --set
  Json list = Json::array();
  const SweptKeys swept = swept_keys(m.experiments);
  GzipWriter curves;
  files.append(curves_csv, curves.write(sweep_curves_header(swept)));
  std::vector<ExperimentDigest> digests;
  digests.reserve(n);
  batch = std::max<std::size_t>(batch, 1);
  for (std::size_t first = 0; first < n; first += batch) {
    const std::vector<TrainOutput> out = load(first, std::min(batch, n - first));
    for (std::size_t k = 0; k < out.size(); ++k) {
      const std::size_t i = first + k;
      const SweepExperiment& ex = m.experiments[i];
      write_train_result(ex.config, out[k], ctx, [&](const std::string& piece) { files.append(i, piece); });
      files.complete(i);
      // a run's rows at a time: what is held does not grow with the repeats
      const std::string prefix = curve_row_prefix(ex, swept.values[i]);
      std::string rows;
      for (const auto& r : out[k].runs) {
        rows.clear();
        append_curve_rows(rows, prefix, r);
        files.append(curves_csv, curves.write(rows));
      }
      Json e;
      e["name"] = ex.name;
      if (!ex.description.empty()) e["description"] = ex.description;
      e["file"] = names[i];
      e["method"] = ex.config.estimator.method;
      e["updater"] = is_gradient_method(ex.config) ? Json(ex.config.updater.name) : Json();
      e["summary"] = summary_json(out[k]);
      list.push_back(e);
      digests.push_back(digest_of(out[k]));
    }
  }
  index["experiments"] = list;
  files.append(curves_csv, curves.finish());
  files.append(summary_csv, sweep_summary_csv(m.experiments, digests, &swept));
  files.append(summary_md, sweep_summary_markdown(m.experiments, digests));
  files.append(index_json, dump_json(index));
  files.commit();
  // the uncompressed curves of an earlier version, when pgbench wrote them: stale beside the new
  folder.remove_ours({kOldCurvesName});
  return digests;
}

namespace {
// the level columns of a table: every experiment's levels by name, in order of first appearance
// (one plant's sweep: its levels; a sweep over plants: each plant's, empty where another's)
std::vector<std::string> level_columns(const std::vector<ExperimentDigest>& out) {
  std::vector<std::string> names;
  for (const auto& o : out)
    for (const auto& l : o.summary.reached)
      if (std::find(names.begin(), names.end(), l.name) == names.end()) names.push_back(l.name);
  return names;
}
// an experiment's episodes to a level; `missing` when it never reached it or has no such level
std::string level_cell(const CurveSummary& m, const std::string& name, const char* missing) {
  for (const auto& l : m.reached)
    if (l.name == name) return l.episode ? std::to_string(*l.episode) : missing;
  return missing;
}
std::string fixed1(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}
// a CSV field, quoted when it holds a comma or a quote (names from array-valued axes)
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}
std::string lr_text(const Config& c) {
  return is_gradient_method(c) && find_updater(c.updater.name).uses_lr ? format_double(c.updater.lr.value_or(0.0)) : "";
}
}  // namespace

SweptKeys swept_keys(const std::vector<SweepExperiment>& ex) {
  SweptKeys s;
  std::vector<Json> docs;
  docs.reserve(ex.size());
  for (const auto& e : ex) docs.push_back(to_json(e.config));
  std::vector<const Json*> ptrs;
  for (const auto& d : docs) ptrs.push_back(&d);
  // the method and updater have their own columns
  for (const auto& k : differing_leaves(ptrs, "."))
    if (k != "estimator.method" && k != "updater.name") s.keys.push_back(k);
  for (std::size_t i = 0; i < docs.size(); ++i) {
    std::map<std::string, const Json*> leaf;
    for (const auto& [path, v] : json_leaves(docs[i], ".")) leaf.emplace(path, v);
    std::vector<std::string> row;
    // empty: a key the config lacks, a null, or one that does not apply to the row's method
    // (updater.lr for CMA-ES, estimator.pgpe.* for ARS)
    for (const auto& k : s.keys) {
      const auto it = leaf.find(k);
      row.push_back(it == leaf.end() || it->second->is_null() || !key_applies(ex[i].config, k) ? std::string()
                    : it->second->is_string() ? it->second->get<std::string>()
                                              : it->second->dump());
    }
    s.values.push_back(std::move(row));
  }
  return s;
}

std::string sweep_summary_csv(const std::vector<SweepExperiment>& ex, const std::vector<ExperimentDigest>& out,
                              const SweptKeys* keys) {
  const SweptKeys swept = keys ? *keys : swept_keys(ex);
  std::string s = "experiment,method,updater";
  for (const auto& k : swept.keys) s += "," + csv_field(k);
  const auto levels = level_columns(out);
  s += ",lr,repeats,episodes,initial";
  for (const auto& l : levels) s += "," + csv_field("episodes_to_" + l);
  s += ",best,best_episode,final,diverged\n";
  for (std::size_t i = 0; i < ex.size(); ++i) {
    const Config& c = ex[i].config;
    const CurveSummary& m = out[i].summary;
    s += csv_field(ex[i].name) + "," + c.estimator.method + "," + updater_column(c);
    for (const auto& v : swept.values[i]) s += "," + csv_field(v);
    s += "," + lr_text(c) + "," + std::to_string(c.protocol.repeats) + "," + std::to_string(c.protocol.episodes) + "," +
         format_double(m.initial);
    for (const auto& l : levels) s += "," + level_cell(m, l, "");
    s += "," + format_double(m.best) + "," + std::to_string(m.best_episode) + "," + format_double(out[i].final) + "," +
         std::to_string(out[i].diverged) + "\n";
  }
  return s;
}

std::string sweep_curves_header(const SweptKeys& keys) {
  std::string s = "experiment,method,updater";
  for (const auto& k : keys.keys) s += "," + csv_field(k);
  return s + ",repeat,seed,episode,cost,status\n";
}

std::string curve_row_prefix(const SweepExperiment& ex, const std::vector<std::string>& swept_values) {
  const Config& c = ex.config;
  std::string id = csv_field(ex.name) + "," + c.estimator.method + "," + updater_column(c);
  for (const auto& v : swept_values) id += "," + csv_field(v);
  return id;
}

void append_curve_rows(std::string& s, const std::string& prefix, const RunResult& r) {
  for (std::size_t p = 0; p < r.eval_episodes.size(); ++p)
    s += prefix + "," + std::to_string(r.repeat) + "," + std::to_string(r.seed) + "," +
         std::to_string(r.eval_episodes[p]) + "," + format_double(r.eval_costs[p]) + "," +
         (r.diverged ? "diverged" : "ok") + "\n";
}

std::string sweep_summary_markdown(const std::vector<SweepExperiment>& ex, const std::vector<ExperimentDigest>& out) {
  const auto levels = level_columns(out);
  std::string s = "| experiment | method | updater | lr | initial |";
  for (const auto& l : levels) s += " " + level_header(l) + " |";
  s += " best | final | diverged |\n|---|---|---|---|---:|";
  for (std::size_t k = 0; k < levels.size(); ++k) s += "---:|";
  s += "---:|---:|---:|\n";
  for (std::size_t i = 0; i < ex.size(); ++i) {
    const Config& c = ex[i].config;
    const CurveSummary& m = out[i].summary;
    s += "| " + ex[i].name + " | " + c.estimator.method + " | " + updater_text(c) + " | " + lr_text(c) + " | " +
         fixed1(m.initial) + " |";
    for (const auto& l : levels) s += " " + level_cell(m, l, "-") + " |";
    s += " " + fixed1(m.best) + " | " + fixed1(out[i].final) + " | " + std::to_string(out[i].diverged) + "/" +
         std::to_string(c.protocol.repeats) + " |\n";
  }
  return s;
}

}  // namespace pgbench
