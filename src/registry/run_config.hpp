#pragma once
// The whole config: the core sections (config/core_config.hpp) and every registered component's own
// section, as the registry's rows declare them. The JSON tree is
//   plant      {name, the named plant's keys}          the plant's section follows plant.name
//   policy     {...}
//   estimator  {method, scale, <name> {...} per estimator with settings}
//   updater    {name, lr, <name> {...} per updater with settings}
//   init       {...}
//   protocol   {...}
// and every result file echoes it fully resolved, with only the chosen components' sections
// (echo_json in config/load.hpp).
#include <span>
#include <string>
#include <vector>

#include "config/core_config.hpp"
#include "config/load.hpp"

namespace pgbench {

// A component's section in the config: /estimator/<name> or /updater/<name>.
struct NamedSection {
  std::string name;
  std::string doc;
  Section value;
};

class Config final : public ConfigBase {
 public:
  // Every default: the default plant's settings and every registered component's section.
  Config();
  Config(const Config&) = default;
  Config& operator=(const Config&) = default;
  Config(Config&&) = default;
  Config& operator=(Config&&) = default;
  ~Config() override = default;

  void describe(ConfigVisitor& v) override;
  std::span<const KeyAlias> aliases() const override;

  // The plant's settings as its own type S (the type the registry row of plant.name declares).
  template <class S>
  S& plant_params() {
    return plant.params.get<S>();
  }
  template <class S>
  const S& plant_params() const {
    return plant.params.get<S>();
  }
  // A component's section by name ("fd", "rprop", ...), as its type S.
  template <class S>
  S& section(const std::string& name) {
    return find_section(name).get<S>();
  }
  template <class S>
  const S& section(const std::string& name) const {
    return const_cast<Config*>(this)->find_section(name).get<S>();
  }

  // Chooses the plant `name` with its default settings (ConfigError for an unknown name); the
  // same as loading {"plant": {"name": name}}.
  void select_plant(const std::string& name);

  std::vector<NamedSection> estimator_sections, updater_sections;

 private:
  Section& find_section(const std::string& name);
  // gives plant.params the settings of the plant named plant.name (its defaults when the name
  // changed); throws ConfigError for an unknown name
  void sync_plant();
};

// Loads defaults < preset (if non-empty) < each --set, without validating. Deprecation warnings
// (keys read at their old places) are appended to `warnings` when given.
Config load_config(const std::string& preset_path, const std::vector<std::string>& sets,
                   std::vector<std::string>* warnings = nullptr);

}  // namespace pgbench
