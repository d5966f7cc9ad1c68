// pgbench validate, config and list: inspecting presets and the registry.
#include <iostream>
#include <memory>

#include "cli/common.hpp"
#include "config/load.hpp"
#include "core/error.hpp"
#include "io/output.hpp"
#include "registry/registry.hpp"
#include "sweep/sweep.hpp"
#include "sweep/tune.hpp"

namespace pgbench::cli {

void setup_validate(CLI::App& sub) {
  auto o = std::make_shared<ConfigOptions>();
  auto file = std::make_shared<std::string>();
  sub.add_option("file", *file, "preset, sweep or tune file to check (- reads a preset from standard input)");
  // --preset FILE and --set as every other command has them
  add_config_options(sub, *o);
  sub.callback([o, file] {
    if (!file->empty() && !o->preset.empty())
      throw UsageError("validate: give the file once, as FILE or as --preset FILE");
    if (file->empty() && o->preset.empty())
      throw UsageError("validate: give the file to check (FILE or --preset FILE)");
    if (!file->empty()) o->preset = *file;
    if (o->preset == "-") {  // standard input holds a preset (a sweep file's presets are relative to its path)
      build_config(*o, {});
      std::cout << "stdin: ok\n";
      return;
    }
    // a sweep file (base / set / experiments / axes) is checked by expanding every experiment
    const Json j = read_json_file(o->preset);
    // a tune file (configurations / methods): its first round's sweep
    if (j.is_object() && j.contains("configurations") && j.contains("methods")) {
      if (!o->sets.empty()) throw UsageError("validate: --set does not apply to a tune file");
      const TuneSpec spec = read_tune_spec(o->preset);
      const auto ex = expand_tune(spec, o->preset);
      std::cout << o->preset << ": ok (tune file: " << spec.methods.size() << " methods x " << spec.configurations
                << " configurations, " << ex.size() << " experiments)\n";
      return;
    }
    if (j.is_object() && (j.contains("experiments") || j.contains("axes") || j.contains("base"))) {
      const auto ex = expand_sweep(o->preset, "", o->sets, {}, {});
      std::cout << o->preset << ": ok (sweep of " << ex.size() << " experiments)\n";
      return;
    }
    build_config(*o, {});
    std::cout << o->preset << ": ok\n";
  });
}

void setup_config(CLI::App& sub) {
  auto o = std::make_shared<ConfigOptions>();
  auto reference = std::make_shared<bool>(false);
  add_config_options(sub, *o);
  sub.add_flag("--reference", *reference, "print the Markdown reference of every key (docs/presets.md)");
  sub.callback([o, reference] {
    if (*reference) {
      std::cout << config_reference_markdown();
      return;
    }
    std::cout << dump_json(echo_json(build_config(*o, {})));
  });
}

void setup_list(CLI::App& sub) {
  sub.callback([] {
    std::cout << "plants:\n";
    for (const auto& e : plant_table()) {
      std::cout << "  " << e.name << "  " << e.description << "\n";
      // its state and action components with their units, in the order of --gains and --state
      Config cfg;
      cfg.select_plant(e.name);
      const auto plant = e.make(cfg);
      const PlantSpec& s = plant->spec();
      std::cout << "    state:";
      for (std::size_t k = 0; k < s.state_dim(); ++k)
        std::cout << " " << s.state_names[k] << " [" << s.state_units[k] << "]";
      std::cout << "\n    action:";
      for (std::size_t k = 0; k < s.action_dim(); ++k)
        std::cout << " " << s.action_names[k] << " [" << s.action_units[k] << "]";
      std::cout << "\n";
    }
    std::cout << "methods (--method; a gradient method takes --update, a direct-search method has its own rule):\n";
    for (const auto& e : method_table())
      std::cout << "  " << e.name << "  [" << e.kind_text() << "]  " << e.description << "\n";
    std::cout << "updaters (--update):\n";
    for (const auto& e : updater_table()) std::cout << "  " << e.name << "  " << e.description << "\n";
  });
}

}  // namespace pgbench::cli
