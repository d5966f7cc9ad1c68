// Sweep files: a base preset, named experiments and axes, expanded into the experiment list.
#include <algorithm>
#include <filesystem>

#include "core/config_key.hpp"
#include "core/error.hpp"
#include "core/file_kind.hpp"
#include "core/input.hpp"
#include "io/jobfile.hpp"
#include "io/sweep_index.hpp"
#include "registry/registry.hpp"
#include "sweep/sweep.hpp"

namespace pgbench {
namespace fs = std::filesystem;

namespace {

// JSON value -> the text that would follow `--set key=`
std::string value_text(const Json& v) { return v.is_string() ? v.get<std::string>() : compact_json(v); }

// The short name of an axis in experiment names: the key's last part ("lr", "noise_level",
// "method"), its section for a name ("updater.name" -> "updater"); the whole dotted key where two
// axes would share a short name.
std::vector<std::string> axis_names(const std::vector<SweepAxis>& axes) {
  std::vector<std::string> out;
  for (const auto& a : axes) {
    const std::string k = key_dotted(a.key);
    const auto dot = k.rfind('.');
    std::string last = dot == std::string::npos ? k : k.substr(dot + 1);
    if (last == "name" && dot != std::string::npos) {
      const std::string section = k.substr(0, dot);
      const auto d2 = section.rfind('.');
      last = d2 == std::string::npos ? section : section.substr(d2 + 1);
    }
    out.push_back(last);
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (std::count(out.begin(), out.end(), out[i]) > 1)
      for (std::size_t j = 0; j < out.size(); ++j)
        if (j != i && out[j] == out[i]) out[j] = key_dotted(axes[j].key);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (std::count(out.begin(), out.end(), out[i]) > 1) out[i] = key_dotted(axes[i].key);
  return out;
}

struct Definition {
  std::string name;
  std::string description;        // its own, else its last preset's with one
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
                                          const std::function<void(Config&)>& apply_flags,
                                          std::vector<std::string>* warnings, const Json* doc) {
  std::vector<Definition> defs;
  std::vector<SweepAxis> axes;
  std::vector<Json> base;
  std::vector<std::string> common_sets;
  if (!base_preset.empty()) {
    base.push_back(read_json_file(base_preset));
    require_kind(base.back(), FileKind::kPreset, base_preset);
  }

  if (!sweep_path.empty()) {
    const Json j = doc ? *doc : read_json_file(sweep_path);
    // another kind of file (a preset, a result): say what it is
    require_kind(j, FileKind::kSweepFile, sweep_path);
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
          std::string preset_description;
          for (auto f = e.begin(); f != e.end(); ++f) {
            if (f.key() == "name") {
              if (!f.value().is_string() || f.value().get<std::string>().empty())
                fail(ptr + "/name", "expected a non-empty string");
              d.name = f.value().get<std::string>();
            } else if (f.key() == "preset") {
              d.presets.push_back(load_preset(f.value(), ptr + "/preset"));
              const Json& p = d.presets.back();
              if (p.contains("description") && p.at("description").is_string())
                preset_description = p.at("description").get<std::string>();
            } else if (f.key() == "set") {
              read_sets(f.value(), ptr + "/set", d.sets);
            } else if (f.key() == "description") {
              if (!f.value().is_string()) fail(ptr + "/description", "expected a string");
              d.description = f.value().get<std::string>();
            } else {
              const std::string hint = did_you_mean(f.key(), {"name", "preset", "set", "description"});
              fail(ptr + "/" + f.key(), "unknown key" + (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
            }
          }
          if (d.name.empty()) fail(ptr + "/name", "every experiment needs a name");
          if (d.description.empty()) d.description = preset_description;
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
  const bool unnamed = defs.empty();
  if (unnamed) defs.push_back(Definition{"run", {}, {}, {}});
  axes.insert(axes.end(), cli_axes.begin(), cli_axes.end());
  const std::vector<std::string> names = axis_names(axes);

  std::vector<SweepExperiment> out;
  for (const auto& d : defs) {
    // cartesian product of the axes, the first axis varying slowest
    std::vector<std::size_t> idx(axes.size(), 0);
    while (true) {
      // "updater=gd,method=fd" for the axes alone, "fd-gd,noise_level=0.05" after a named experiment
      std::string name = unnamed && !axes.empty() ? std::string() : d.name, axis_part;
      Config cfg;
      for (const auto& b : base)
        apply_json(b, cfg, sweep_path.empty() ? base_preset : sweep_path + " (base)", warnings);
      for (const auto& p : d.presets) apply_json(p, cfg, sweep_path + " (" + d.name + ")", warnings);
      for (const auto& s : common_sets) apply_set(s, cfg, warnings);
      for (const auto& s : d.sets) apply_set(s, cfg, warnings);
      for (std::size_t a = 0; a < axes.size(); ++a) {
        apply_set(axes[a].key + "=" + axes[a].values[idx[a]], cfg, warnings);
        name += (name.empty() ? "" : ",") + names[a] + "=" + axes[a].values[idx[a]];
        axis_part += (axis_part.empty() ? "" : ", ") + names[a] + " = " + axes[a].values[idx[a]];
      }
      for (const auto& s : sets) apply_set(s, cfg, warnings);
      if (apply_flags) apply_flags(cfg);
      resolve(cfg);
      try {
        validate(cfg);
      } catch (const ConfigError& e) {
        throw ConfigError("experiment " + name + ": " + e.what());
      }
      for (const auto& prev : out)
        if (prev.name == name) throw ConfigError("experiment name " + name + " is used twice");
      std::string description = d.description;
      if (!description.empty() && !axis_part.empty()) description += " (" + axis_part + ")";
      out.push_back({name, cfg, description});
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

void check_experiment_names(const std::vector<SweepExperiment>& experiments) {
  for (const auto& e : experiments)
    if (const std::string why = experiment_name_problem(e.name); !why.empty())
      throw ConfigError("experiment name \"" + e.name + "\" cannot name its result file " + e.name + ".json: " + why +
                        " (reserved: " + join_names(reserved_experiment_names(), ", ") + ")");
}

}  // namespace pgbench
