#include "plant/plant.hpp"

namespace pgbench {

std::size_t PlantSpec::state_index(const std::string& name) const {
  for (std::size_t k = 0; k < state_names.size(); ++k)
    if (state_names[k] == name) return k;
  return state_names.size();
}

}  // namespace pgbench
