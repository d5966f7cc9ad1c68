#pragma once
// The one table of components: plants, gradient estimators and update rules, each with its
// name, a one-line description and a factory. Nothing registers itself; adding a component is
// a file, a row here, a test and a preset (docs/extending.md).
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "estimators/estimator.hpp"
#include "plant/plant.hpp"
#include "registry_names.hpp"
#include "updaters/updater.hpp"

namespace pgbench {

struct PlantEntry {
  const char* name;
  const char* description;
  std::unique_ptr<Plant> (*make)(const PlantConfig&);
};
struct EstimatorEntry {
  const char* name;
  const char* description;
  std::unique_ptr<Estimator> (*make)(const Config&);
};
struct UpdaterEntry {
  const char* name;
  const char* description;
  std::unique_ptr<Updater> (*make)(const Config&);
};

std::span<const PlantEntry> plant_table();
std::span<const EstimatorEntry> estimator_table();
std::span<const UpdaterEntry> updater_table();

// Look-ups by name; an unknown name throws ConfigError with "did you mean".
std::unique_ptr<Plant> make_plant(const PlantConfig& cfg);
std::unique_ptr<Estimator> make_estimator(const Config& cfg);
std::unique_ptr<Updater> make_updater(const Config& cfg);

}  // namespace pgbench
