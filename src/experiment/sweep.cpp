#include "experiment/sweep.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>

#include "core/error.hpp"
#include "io/input.hpp"
#include "io/jobfile.hpp"
#include "io/output.hpp"
#include "io/results.hpp"
#include "pgbench/build_info.hpp"
#include "runner/progress.hpp"
#include "runner/thread_pool.hpp"

namespace pgbench {
namespace fs = std::filesystem;
namespace {

// JSON value -> the text that would follow `--set key=`
std::string value_text(const Json& v) { return v.is_string() ? v.get<std::string>() : compact_json(v); }

// "updater.lr" (or "/updater/lr") and "0.01" -> "updater.lr=0.01"
std::string axis_label(const std::string& key, const std::string& value) {
  std::string k = key[0] == '/' ? key.substr(1) : key;
  std::replace(k.begin(), k.end(), '/', '.');
  return k + "=" + value;
}

struct Definition {
  std::string name;
  std::vector<Json> presets;      // applied in order (objects)
  std::vector<std::string> sets;  // key=value
};

}  // namespace

void split_sets(const std::vector<std::string>& sets, std::vector<std::string>& plain, std::vector<SweepAxis>& axes) {
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    const std::string value = eq == std::string::npos ? "" : s.substr(eq + 1);
    if (eq == std::string::npos || value.find(',') == std::string::npos || value[0] == '[' || value[0] == '{') {
      plain.push_back(s);
      continue;
    }
    SweepAxis a{s.substr(0, eq), {}};
    std::size_t start = 0;
    while (true) {
      const auto comma = value.find(',', start);
      a.values.push_back(value.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    axes.push_back(a);
  }
}

std::vector<SweepExperiment> expand_sweep(const std::string& sweep_path, const std::string& base_preset,
                                          const std::vector<std::string>& sets, const std::vector<SweepAxis>& cli_axes,
                                          const std::function<void(Config&)>& apply_flags) {
  std::vector<Definition> defs;
  std::vector<SweepAxis> axes;
  std::vector<Json> base;
  std::vector<std::string> common_sets;
  if (!base_preset.empty()) base.push_back(read_json_file(base_preset));

  if (!sweep_path.empty()) {
    const Json j = read_json_file(sweep_path);
    const std::filesystem::path dir = std::filesystem::path(sweep_path).parent_path();
    auto fail = [&](const std::string& ptr, const std::string& msg) {
      throw ConfigError(sweep_path + ": " + ptr + ": " + msg);
    };
    auto load_preset = [&](const Json& v, const std::string& ptr) -> Json {
      if (v.is_object()) return v;
      if (!v.is_string()) fail(ptr, "expected a preset file name or an inline preset object");
      return read_json_file((dir / v.get<std::string>()).string());
    };
    auto read_sets = [&](const Json& v, const std::string& ptr, std::vector<std::string>& out) {
      if (!v.is_object()) fail(ptr, "expected an object of key: value overrides");
      for (auto it = v.begin(); it != v.end(); ++it) out.push_back(it.key() + "=" + value_text(it.value()));
    };
    if (!j.is_object()) fail("", "the top level must be a JSON object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k == "description") continue;
      if (k == "base") {
        base.push_back(load_preset(it.value(), "/base"));
      } else if (k == "set") {
        read_sets(it.value(), "/set", common_sets);
      } else if (k == "experiments") {
        if (!it.value().is_array()) fail("/experiments", "expected an array");
        for (std::size_t i = 0; i < it.value().size(); ++i) {
          const Json& e = it.value()[i];
          const std::string ptr = "/experiments/" + std::to_string(i);
          if (!e.is_object()) fail(ptr, "expected an object with name, preset and/or set");
          Definition d;
          for (auto f = e.begin(); f != e.end(); ++f) {
            if (f.key() == "name") {
              if (!f.value().is_string() || f.value().get<std::string>().empty())
                fail(ptr + "/name", "expected a non-empty string");
              d.name = f.value().get<std::string>();
            } else if (f.key() == "preset") {
              d.presets.push_back(load_preset(f.value(), ptr + "/preset"));
            } else if (f.key() == "set") {
              read_sets(f.value(), ptr + "/set", d.sets);
            } else if (f.key() != "description") {
              const std::string hint = did_you_mean(f.key(), {"name", "preset", "set", "description"});
              fail(ptr + "/" + f.key(), "unknown key" + (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
            }
          }
          if (d.name.empty()) fail(ptr + "/name", "every experiment needs a name");
          defs.push_back(d);
        }
      } else if (k == "axes") {
        if (!it.value().is_object()) fail("/axes", "expected an object of key: [values]");
        for (auto a = it.value().begin(); a != it.value().end(); ++a) {
          if (!a.value().is_array() || a.value().empty())
            fail("/axes/" + a.key(), "expected a non-empty array of values");
          SweepAxis ax{a.key(), {}};
          for (const auto& v : a.value()) ax.values.push_back(value_text(v));
          axes.push_back(ax);
        }
      } else {
        const std::string hint = did_you_mean(k, {"base", "set", "experiments", "axes", "description"});
        fail("/" + k, "unknown key" + (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
      }
    }
  }
  if (defs.empty()) defs.push_back(Definition{"run", {}, {}});
  axes.insert(axes.end(), cli_axes.begin(), cli_axes.end());

  std::vector<SweepExperiment> out;
  for (const auto& d : defs) {
    // cartesian product of the axes, the first axis varying slowest
    std::vector<std::size_t> idx(axes.size(), 0);
    while (true) {
      std::string name = d.name;
      Config cfg;
      for (const auto& b : base) apply_json(b, cfg, sweep_path.empty() ? base_preset : sweep_path + " (base)");
      for (const auto& p : d.presets) apply_json(p, cfg, sweep_path + " (" + d.name + ")");
      for (const auto& s : common_sets) apply_set(s, cfg);
      for (const auto& s : d.sets) apply_set(s, cfg);
      for (std::size_t a = 0; a < axes.size(); ++a) {
        apply_set(axes[a].key + "=" + axes[a].values[idx[a]], cfg);
        name += "_" + axis_label(axes[a].key, axes[a].values[idx[a]]);
      }
      for (const auto& s : sets) apply_set(s, cfg);
      if (apply_flags) apply_flags(cfg);
      resolve(cfg);
      try {
        validate(cfg);
      } catch (const ConfigError& e) {
        throw ConfigError("experiment " + name + ": " + e.what());
      }
      for (const auto& prev : out)
        if (prev.name == name) throw ConfigError("experiment name " + name + " is used twice");
      out.push_back({name, cfg});
      // next combination
      std::size_t a = axes.size();
      while (a > 0) {
        --a;
        if (++idx[a] < axes[a].values.size()) break;
        idx[a] = 0;
        if (a == 0) {
          a = axes.size() + 1;
          break;
        }
      }
      if (axes.empty() || a == axes.size() + 1) break;
    }
  }
  return out;
}

std::vector<SweepJob> sweep_jobs(const std::vector<SweepExperiment>& experiments) {
  std::vector<SweepJob> jobs;
  for (std::size_t e = 0; e < experiments.size(); ++e)
    for (int r = 0; r < experiments[e].config.protocol.repeats; ++r)
      jobs.push_back({jobs.size(), e, r, experiments[e].name + "/" + std::to_string(r),
                      job_config_hash(experiments[e].config, r)});
  return jobs;
}

std::string sweep_definition_hash(const std::vector<SweepExperiment>& experiments) {
  std::string text = "pgbench-sweep/1\n";
  for (const auto& e : experiments) text += e.name + "\n" + to_json(e.config).dump() + "\n";
  return hex64(fnv1a64(text));
}

void check_experiment_names(const std::vector<SweepExperiment>& experiments) {
  for (const auto& e : experiments)
    if (e.name.find('/') != std::string::npos || e.name.size() > 200 || e.name == "." || e.name == ".." ||
        e.name == "jobs" || is_temporary_name(e.name))
      throw ConfigError("experiment name \"" + e.name +
                        "\" cannot be a file name (no '/', not \".\", \"..\" or \"jobs\", at most 200 bytes)");
}

fs::path job_file_path(const fs::path& dir, const std::string& experiment, int repeat) {
  return dir / "jobs" / experiment / (std::to_string(repeat) + ".json");
}

namespace {
constexpr const char* kManifestFormat = "pgbench-sweep/1";
fs::path manifest_path(const fs::path& dir) { return dir / "jobs" / "sweep.json"; }

std::string manifest_text(const SweepManifest& m) {
  Json j;
  j["format"] = kManifestFormat;
  j["sweep_hash"] = m.hash;
  j["sweep"] = m.sweep;
  std::size_t jobs = 0;
  Json list = Json::array();
  for (const auto& e : m.experiments) {
    jobs += static_cast<std::size_t>(e.config.protocol.repeats);
    Json x;
    x["name"] = e.name;
    x["config"] = to_json(e.config);
    list.push_back(x);
  }
  j["jobs"] = jobs;
  j["experiments"] = list;
  return dump_json(j);
}
}  // namespace

void write_sweep_manifest(const fs::path& dir, const SweepManifest& m) {
  const fs::path p = manifest_path(dir);
  const std::string text = manifest_text(m);
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw OutputError("cannot create " + p.parent_path().string() + ": " + ec.message());
  if (fs::exists(p, ec)) {
    std::string old;
    try {
      old = read_input_file(p.string());
    } catch (const std::exception&) {
    }
    if (old == text) return;  // shards of one sweep write the same manifest
    const Json j = Json::parse(old, nullptr, false);
    const std::string old_hash = j.is_object() ? j.value("sweep_hash", "") : "";
    if (old_hash != m.hash)
      spdlog::warn("sweep: {} held sweep {}, now {}; job files whose config hash matches are kept", p.string(),
                   old_hash.empty() ? "(unreadable)" : old_hash, m.hash);
  }
  write_output(p.string(), text);
}

SweepManifest read_sweep_manifest(const fs::path& dir) {
  const fs::path p = manifest_path(dir);
  std::error_code ec;
  if (!fs::exists(p, ec))
    throw InputError(dir.string() + " is not a sweep's output folder (no " + p.string() + "; run pgbench sweep -o " +
                     dir.string() + " first)");
  const Json j = parse_json_text(read_input_file(p.string()), p.string());
  SweepManifest m;
  try {
    if (j.value("format", "") != kManifestFormat) throw ConfigError("format is not " + std::string(kManifestFormat));
    m.hash = j.at("sweep_hash").get<std::string>();
    m.sweep = j.at("sweep").get<std::string>();
    for (const auto& x : j.at("experiments")) {
      SweepExperiment e;
      e.name = x.at("name").get<std::string>();
      apply_json(x.at("config"), e.config, p.string());
      resolve(e.config);
      validate(e.config);
      m.experiments.push_back(e);
    }
  } catch (const Json::exception& e) {
    throw ConfigError(p.string() + ": malformed sweep manifest: " + e.what());
  } catch (const ConfigError& e) {
    throw ConfigError(p.string() + ": malformed sweep manifest: " + e.what());
  }
  check_experiment_names(m.experiments);
  if (sweep_definition_hash(m.experiments) != m.hash)
    throw ConfigError(p.string() + ": the experiments do not match sweep_hash " + m.hash +
                      " (an edited manifest, or one from another pgbench version)");
  return m;
}

namespace {
// A job file that is a finished run of `job`, or nullopt with the reason.
std::optional<JobRecord> valid_job(const fs::path& path, const SweepJob& job, std::string& why) {
  auto rec = read_job_file(path, why);
  if (!rec) return std::nullopt;
  if (rec->config_hash != job.hash) {
    why = "config hash " + rec->config_hash + ", expected " + job.hash + " (another config)";
    return std::nullopt;
  }
  if (rec->repeat != job.repeat || rec->id != job.id) {
    why = "it holds job " + rec->id + ", not " + job.id;
    return std::nullopt;
  }
  return rec;
}
}  // namespace

std::vector<std::vector<std::size_t>> group_jobs(const std::vector<SweepJob>& jobs, int threads,
                                                 std::size_t group_size) {
  // runs of consecutive jobs of one experiment, each split into groups of at most group_size;
  // smaller groups when there are few jobs, so that every worker gets about 8 groups to keep
  // the load even (the groups' run times differ between experiments)
  const std::size_t workers = threads > 0 ? static_cast<std::size_t>(threads) : 1;
  group_size = std::clamp<std::size_t>(jobs.size() / (8 * workers), 1, std::max<std::size_t>(group_size, 1));
  std::vector<std::vector<std::size_t>> out;
  for (std::size_t begin = 0; begin < jobs.size();) {
    std::size_t end = begin;
    while (end < jobs.size() && jobs[end].experiment == jobs[begin].experiment) ++end;
    // enough groups per experiment for the workers only when the sweep is a single experiment
    const bool alone = begin == 0 && end == jobs.size();
    for (const auto& g : make_groups(end - begin, alone ? threads : 1, group_size)) {
      std::vector<std::size_t> group;
      for (std::size_t i : g) group.push_back(begin + i);
      out.push_back(std::move(group));
    }
    begin = end;
  }
  return out;
}

std::vector<SweepJob> pending_jobs(const std::vector<SweepExperiment>& experiments,
                                   const std::vector<SweepJob>& selected, const fs::path& dir) {
  std::vector<SweepJob> out;
  std::size_t other_builds = 0;
  std::string other_commit;
  for (const auto& job : selected) {
    std::string why;
    const fs::path p = job_file_path(dir, experiments[job.experiment].name, job.repeat);
    if (const auto rec = valid_job(p, job, why)) {
      if (rec->git_commit != build::kGitCommit) {
        ++other_builds;
        other_commit = rec->git_commit;
      }
      continue;
    }
    if (fs::exists(p)) spdlog::warn("sweep: job {}: {} is not taken ({}); running it again", job.id, p.string(), why);
    out.push_back(job);
  }
  if (other_builds)
    spdlog::warn(
        "sweep: {} finished jobs were run by pgbench {} (this is {}); they are kept, as their configs "
        "match. If the numerical code changed in between, remove {} to run them again",
        other_builds, other_commit, build::kGitCommit, (dir / "jobs").string());
  return out;
}

std::size_t run_sweep_jobs(const std::vector<SweepExperiment>& experiments, const std::vector<SweepJob>& jobs,
                           const fs::path& dir, const std::string& sweep_hash, const RunContext& ctx, int threads,
                           Progress* progress, const std::atomic<bool>* stop) {
  const bool log_each = !stderr_is_terminal();
  std::atomic<std::size_t> finished{0};
  std::vector<std::atomic<int>> remaining(experiments.size());  // of this call's jobs
  for (const auto& job : jobs) remaining[job.experiment].fetch_add(1);
  // the repeats of one experiment step together in groups (which keeps the plant's lanes
  // full); results do not depend on the grouping, so each job file is what the job gives alone
  const auto groups = group_jobs(jobs, threads);
  parallel_for(
      groups.size(), threads,
      [&](std::size_t g) {
        const SweepExperiment& ex = experiments[jobs[groups[g].front()].experiment];
        std::vector<int> repeats;
        for (std::size_t j : groups[g]) repeats.push_back(jobs[j].repeat);
        const auto t0 = std::chrono::steady_clock::now();
        auto results = run_learning_group(ex.config, repeats, progress ? &progress->episodes() : nullptr, stop);
        // a group's wall time, shared among its jobs
        const double share = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                             static_cast<double>(groups[g].size());
        for (std::size_t k = 0; k < groups[g].size(); ++k) {
          const SweepJob& job = jobs[groups[g][k]];
          JobRecord rec;
          rec.run = std::move(results[k]);
          if (rec.run.stopped) return;  // cut short: not a result
          rec.wall_time_s = share;
          rec.id = job.id;
          rec.experiment = ex.name;
          rec.repeat = job.repeat;
          rec.config_hash = job.hash;
          rec.sweep_hash = sweep_hash;
          const fs::path p = job_file_path(dir, ex.name, job.repeat);
          std::error_code ec;
          fs::create_directories(p.parent_path(), ec);
          if (ec) throw OutputError("cannot create " + p.parent_path().string() + ": " + ec.message());
          write_output(p.string(), job_file_text(rec, ctx));
          finished.fetch_add(1);
          if (progress) progress->job_done();
          if (remaining[job.experiment].fetch_sub(1) == 1 && log_each) spdlog::info("sweep: {} done", ex.name);
        }
      },
      [&] {
        if (progress) progress->draw();
      },
      250, stop);
  if (progress) progress->finish();
  return finished.load();
}

std::vector<TrainOutput> run_sweep_in_memory(const std::vector<SweepExperiment>& experiments, int threads,
                                             std::size_t group_size) {
  const auto jobs = sweep_jobs(experiments);
  std::vector<std::vector<RunResult>> runs(experiments.size());
  for (std::size_t e = 0; e < experiments.size(); ++e)
    runs[e].resize(static_cast<std::size_t>(experiments[e].config.protocol.repeats));
  const auto groups = group_jobs(jobs, threads, group_size);
  parallel_for(groups.size(), threads, [&](std::size_t g) {
    const std::size_t e = jobs[groups[g].front()].experiment;
    std::vector<int> repeats;
    for (std::size_t j : groups[g]) repeats.push_back(jobs[j].repeat);
    auto results = run_learning_group(experiments[e].config, repeats);
    for (std::size_t k = 0; k < repeats.size(); ++k)
      runs[e][static_cast<std::size_t>(repeats[k])] = std::move(results[k]);
  });
  std::vector<TrainOutput> out(experiments.size());
  parallel_for(experiments.size(), threads,
               [&](std::size_t e) { out[e] = aggregate_runs(experiments[e].config, std::move(runs[e])); });
  return out;
}

std::vector<TrainOutput> gather_sweep(const SweepManifest& m, const std::vector<fs::path>& dirs, double* job_seconds,
                                      int threads) {
  std::vector<std::string> missing, duplicate;
  std::vector<std::vector<RunResult>> runs(m.experiments.size());
  double seconds = 0.0;
  for (const auto& job : sweep_jobs(m.experiments)) {
    std::vector<std::string> found_in;
    std::vector<std::string> reasons;
    std::optional<JobRecord> first;
    for (const auto& d : dirs) {
      std::string why;
      const fs::path p = job_file_path(d, m.experiments[job.experiment].name, job.repeat);
      auto rec = valid_job(p, job, why);
      if (!rec) {
        if (fs::exists(p)) reasons.push_back(p.string() + ": " + why);
        continue;
      }
      found_in.push_back(d.string());
      if (!first) first = std::move(rec);
    }
    for (const auto& r : reasons) spdlog::warn("merge: job {} not taken from {}", job.id, r);
    if (found_in.empty()) {
      missing.push_back(std::to_string(job.index) + " " + job.id);
      continue;
    }
    if (found_in.size() > 1) {
      std::string where;
      for (const auto& f : found_in) where += (where.empty() ? "" : ", ") + f;
      duplicate.push_back(std::to_string(job.index) + " " + job.id + " (in " + where + ")");
    }
    seconds += first->wall_time_s;
    runs[job.experiment].push_back(std::move(first->run));
  }
  if (!missing.empty() || !duplicate.empty()) {
    std::string msg = "merge: the job files do not form sweep " + m.hash + " exactly once:";
    for (const auto& x : missing) msg += "\n  missing   " + x;
    for (const auto& x : duplicate) msg += "\n  duplicate " + x;
    msg += "\n" + std::to_string(missing.size()) + " missing, " + std::to_string(duplicate.size()) + " duplicate";
    throw ConfigError(msg);
  }
  if (job_seconds) *job_seconds = seconds;
  std::vector<TrainOutput> out(m.experiments.size());
  parallel_for(m.experiments.size(), threads,
               [&](std::size_t e) { out[e] = aggregate_runs(m.experiments[e].config, std::move(runs[e])); });
  return out;
}

void write_sweep_outputs(const fs::path& dir, const SweepManifest& m, const std::vector<TrainOutput>& out,
                         const RunContext& ctx) {
  check_writable((dir / "index.json").string());
  for (const auto& e : m.experiments) check_writable((dir / (e.name + ".json")).string());
  Json index;
  index["context"] = context_json(ctx);
  index["sweep"] = m.sweep;
  Json list = Json::array();
  for (std::size_t i = 0; i < m.experiments.size(); ++i) {
    const std::string file = m.experiments[i].name + ".json";
    write_output((dir / file).string(), dump_json(train_result_json(m.experiments[i].config, out[i], ctx)));
    Json e;
    e["name"] = m.experiments[i].name;
    e["file"] = file;
    e["method"] = m.experiments[i].config.estimator.method;
    e["updater"] = m.experiments[i].config.updater.name;
    e["summary"] = summary_json(out[i].summary);
    list.push_back(e);
  }
  index["experiments"] = list;
  write_output((dir / "summary.csv").string(), sweep_summary_csv(m.experiments, out));
  write_output((dir / "summary.md").string(), sweep_summary_markdown(m.experiments, out));
  write_output((dir / "index.json").string(), dump_json(index));
}

namespace {
std::string opt(const std::optional<int>& v) { return v ? std::to_string(*v) : ""; }
std::string fixed1(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}
int diverged_count(const TrainOutput& o) {
  int n = 0;
  for (const auto& r : o.runs) n += r.diverged ? 1 : 0;
  return n;
}
// a CSV field, quoted when it holds a comma or a quote (names from array-valued axes)
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}
std::string lr_text(const Config& c) { return c.updater.name == "gd" ? format_double(c.updater.lr.value_or(0.0)) : ""; }
}  // namespace

std::string sweep_summary_csv(const std::vector<SweepExperiment>& ex, const std::vector<TrainOutput>& out) {
  std::string s =
      "name,method,updater,lr,repeats,episodes,initial,episodes_to_120,episodes_to_80,best,best_episode,final,"
      "diverged\n";
  for (std::size_t i = 0; i < ex.size(); ++i) {
    const Config& c = ex[i].config;
    const CurveSummary& m = out[i].summary;
    s += csv_field(ex[i].name) + "," + c.estimator.method + "," + c.updater.name + "," + lr_text(c) + "," +
         std::to_string(c.protocol.repeats) + "," + std::to_string(c.protocol.episodes) + "," +
         format_double(m.initial) + "," + opt(m.to_120) + "," + opt(m.to_80) + "," + format_double(m.best) + "," +
         std::to_string(m.best_episode) + "," + format_double(out[i].curve.back().mean) + "," +
         std::to_string(diverged_count(out[i])) + "\n";
  }
  return s;
}

std::string sweep_summary_markdown(const std::vector<SweepExperiment>& ex, const std::vector<TrainOutput>& out) {
  std::string s =
      "| experiment | method | updater | lr | initial | > -120 | > -80 | best | final | diverged |\n"
      "|---|---|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t i = 0; i < ex.size(); ++i) {
    const Config& c = ex[i].config;
    const CurveSummary& m = out[i].summary;
    s += "| " + ex[i].name + " | " + c.estimator.method + " | " + c.updater.name + " | " + lr_text(c) + " | " +
         fixed1(m.initial) + " | " + (m.to_120 ? std::to_string(*m.to_120) : "-") + " | " +
         (m.to_80 ? std::to_string(*m.to_80) : "-") + " | " + fixed1(m.best) + " | " +
         fixed1(out[i].curve.back().mean) + " | " + std::to_string(diverged_count(out[i])) + "/" +
         std::to_string(c.protocol.repeats) + " |\n";
  }
  return s;
}

}  // namespace pgbench
