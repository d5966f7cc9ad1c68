#include "registry.hpp"

#include <array>

#include "config/load.hpp"
#include "core/error.hpp"
#include "estimators/factories.hpp"
#include "plant/cart_pole.hpp"

namespace pgbench {
namespace {

std::unique_ptr<Plant> make_cart_pole(const PlantConfig& c) { return std::make_unique<CartPole>(c); }
std::unique_ptr<Updater> make_rprop(const Config& c) { return make_rprop_updater(c, "rprop"); }
std::unique_ptr<Updater> make_irprop_minus(const Config& c) { return make_rprop_updater(c, "irprop-"); }
std::unique_ptr<Updater> make_irprop_plus(const Config& c) { return make_rprop_updater(c, "irprop+"); }

// --- the registry ----------------------------------------------------------------------------
constexpr std::array kPlants{
    PlantEntry{"cartpole", "cart-pole of Appendix VI, RK4; noisy when plant.noise_level > 0", make_cart_pole},
};
constexpr std::array kEstimators{
    EstimatorEntry{"fd", "finite differences with a deterministic policy (eq. 3 or the per-parameter pseudocode)",
                   make_fd_estimator},
    EstimatorEntry{"vpg", "'vanilla' likelihood-ratio gradient with the optimal time-dependent baseline",
                   make_vpg_estimator},
    EstimatorEntry{"enac", "episodic natural actor-critic: returns regressed on summed scores and a constant",
                   make_enac_estimator},
};
constexpr std::array kUpdaters{
    UpdaterEntry{"gd", "gradient ascent with constant learning rate updater.lr", make_gd_updater},
    UpdaterEntry{"rprop", "Rprop of Section II-D (sign-based steps, no backtracking)", make_rprop},
    UpdaterEntry{"irprop-", "iRprop- (Igel & Huesken): no step and no adaptation after a sign change",
                 make_irprop_minus},
    UpdaterEntry{"irprop+", "iRprop+ (Igel & Huesken): as iRprop-, and undo the last step if J got worse",
                 make_irprop_plus},
};
// ----------------------------------------------------------------------------------------------

template <class Table>
std::vector<std::string> names(const Table& t) {
  std::vector<std::string> v;
  for (const auto& e : t) v.emplace_back(e.name);
  return v;
}

template <class Table>
const auto& find(const Table& t, const std::string& name, const char* what) {
  for (const auto& e : t)
    if (name == e.name) return e;
  const std::string hint = did_you_mean(name, names(t));
  throw ConfigError(std::string("unknown ") + what + " \"" + name + "\"" +
                    (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
}

}  // namespace

std::span<const PlantEntry> plant_table() { return kPlants; }
std::span<const EstimatorEntry> estimator_table() { return kEstimators; }
std::span<const UpdaterEntry> updater_table() { return kUpdaters; }

const std::vector<std::string>& plant_names() {
  static const std::vector<std::string> v = names(kPlants);
  return v;
}
const std::vector<std::string>& estimator_names() {
  static const std::vector<std::string> v = names(kEstimators);
  return v;
}
const std::vector<std::string>& updater_names() {
  static const std::vector<std::string> v = names(kUpdaters);
  return v;
}

std::unique_ptr<Plant> make_plant(const PlantConfig& cfg) { return find(kPlants, cfg.name, "plant").make(cfg); }
std::unique_ptr<Estimator> make_estimator(const Config& cfg) {
  return find(kEstimators, cfg.estimator.method, "estimator").make(cfg);
}
std::unique_ptr<Updater> make_updater(const Config& cfg) {
  return find(kUpdaters, cfg.updater.name, "updater").make(cfg);
}

}  // namespace pgbench
