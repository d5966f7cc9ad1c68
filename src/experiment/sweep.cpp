#include "experiment/sweep.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>

#include "core/error.hpp"
#include "io/output.hpp"
#include "runner/progress.hpp"
#include "runner/thread_pool.hpp"

namespace pgbench {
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

std::vector<TrainOutput> run_sweep(const std::vector<SweepExperiment>& experiments, int threads, Progress* progress) {
  // flatten (experiment, repeat) into one job list, in definition order
  std::vector<std::pair<std::size_t, int>> jobs;
  std::vector<std::vector<RunResult>> runs(experiments.size());
  for (std::size_t e = 0; e < experiments.size(); ++e) {
    runs[e].resize(static_cast<std::size_t>(experiments[e].config.protocol.repeats));
    for (int r = 0; r < experiments[e].config.protocol.repeats; ++r) jobs.emplace_back(e, r);
  }
  const bool log_each = !stderr_is_terminal();
  std::vector<std::atomic<int>> remaining(experiments.size());
  for (std::size_t e = 0; e < experiments.size(); ++e) remaining[e] = experiments[e].config.protocol.repeats;
  parallel_for(
      jobs.size(), threads,
      [&](std::size_t j) {
        const auto [e, r] = jobs[j];
        runs[e][static_cast<std::size_t>(r)] =
            run_learning(experiments[e].config, r, progress ? &progress->episodes() : nullptr);
        if (progress) progress->job_done();
        if (remaining[e].fetch_sub(1) == 1 && log_each) spdlog::info("sweep: {} done", experiments[e].name);
      },
      [&] {
        if (progress) progress->draw();
      });
  if (progress) progress->finish();
  std::vector<TrainOutput> out;
  out.reserve(experiments.size());
  for (std::size_t e = 0; e < experiments.size(); ++e)
    out.push_back(aggregate_runs(experiments[e].config, std::move(runs[e])));
  return out;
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
