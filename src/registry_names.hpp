#pragma once
// The names in the component registry (registry.cpp), for config validation and help texts.
#include <string>
#include <vector>

namespace pgbench {
const std::vector<std::string>& plant_names();
const std::vector<std::string>& estimator_names();
const std::vector<std::string>& updater_names();
}  // namespace pgbench
