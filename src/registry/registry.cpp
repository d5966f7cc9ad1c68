#include "registry/registry.hpp"

#include <array>

#include "core/error.hpp"
#include "core/text.hpp"
#include "estimators/factories.hpp"
#include "plant/cart_pole.hpp"

namespace pgbench {
namespace {

// --- component-specific pieces that have no file of their own ----------------------------------
std::unique_ptr<Plant> make_cart_pole(const Config& c) { return std::make_unique<CartPole>(c.plant, c.protocol.start); }
void validate_cart_pole(const Config& c) {
  const auto& p = c.plant;
  if (p.target_angle >= p.fail_angle) throw ConfigError("/plant/target_angle: must be below /plant/fail_angle");
  if (p.target_position >= p.fail_position)
    throw ConfigError("/plant/target_position: must be below /plant/fail_position");
}

// the likelihood-ratio estimators take protocol.episodes_per_update episodes
int per_update_episodes(const Config& c, const ParamLayout&) { return c.protocol.episodes_per_update; }
std::string per_update_key(const Config& c, const ParamLayout&) {
  return "/protocol/episodes_per_update (" + std::to_string(c.protocol.episodes_per_update) + ")";
}
int fd_episodes(const Config& c, const ParamLayout& l) {
  return fd_episodes_per_estimate(c.estimator.fd, c.protocol.episodes_per_update, l.gains());
}
std::string fd_episodes_key(const Config& c, const ParamLayout& l) {
  if (c.estimator.fd.variant != "sequential") return per_update_key(c, l);
  return "/estimator/fd/perturbations_per_parameter (1 + " + std::to_string(l.gains()) +
         "K = " + std::to_string(fd_episodes(c, l)) + " episodes per update)";
}
void validate_fd(const Config& c, const ParamLayout&) {
  if (c.estimator.fd.variant == "regression" && c.protocol.episodes_per_update < 2)
    throw ConfigError("/protocol/episodes_per_update: FD's regression needs at least 2 rollouts per estimate");
}

std::unique_ptr<Updater> make_rprop(const Config& c, const ParamLayout& l) { return make_rprop_updater(c, l, "rprop"); }
std::unique_ptr<Updater> make_irprop_minus(const Config& c, const ParamLayout& l) {
  return make_rprop_updater(c, l, "irprop-");
}
std::unique_ptr<Updater> make_irprop_plus(const Config& c, const ParamLayout& l) {
  return make_rprop_updater(c, l, "irprop+");
}
void validate_rprop(const Config& c) {
  const auto& r = c.updater.rprop;
  if (r.delta_min > r.delta_max)
    throw ConfigError("/updater/rprop/delta_min: must not exceed /updater/rprop/delta_max");
  if (r.delta0 < r.delta_min || r.delta0 > r.delta_max)
    throw ConfigError("/updater/rprop/delta0: must lie in [delta_min, delta_max]");
}

// --- the registry ----------------------------------------------------------------------------
constexpr std::array kPlants{
    PlantEntry{"cartpole", "cart-pole of Appendix VI, RK4; noisy when plant.noise_level > 0", make_cart_pole,
               validate_cart_pole},
};
constexpr std::array kEstimators{
    EstimatorEntry{"fd", "finite differences with a deterministic policy (eq. 3 or the per-parameter pseudocode)",
                   0.001, false, make_fd_estimator, fd_episodes, fd_episodes_key, validate_fd},
    EstimatorEntry{"vpg", "'vanilla' likelihood-ratio gradient with the optimal time-dependent baseline", 0.2, true,
                   make_vpg_estimator, per_update_episodes, per_update_key, nullptr},
    EstimatorEntry{"enac", "episodic natural actor-critic: returns regressed on summed scores and a constant", 0.01,
                   true, make_enac_estimator, per_update_episodes, per_update_key, nullptr},
};
constexpr std::array kUpdaters{
    UpdaterEntry{"gd", "gradient ascent with constant learning rate updater.lr", true, make_gd_updater, nullptr},
    UpdaterEntry{"rprop", "Rprop of Section II-D (sign-based steps, no backtracking)", false, make_rprop,
                 validate_rprop},
    UpdaterEntry{"irprop-", "iRprop- (Igel & Huesken): no step and no adaptation after a sign change", false,
                 make_irprop_minus, validate_rprop},
    UpdaterEntry{"irprop+", "iRprop+ (Igel & Huesken): as iRprop-, and undo the last step if J got worse", false,
                 make_irprop_plus, validate_rprop},
};
// ----------------------------------------------------------------------------------------------

template <class Table>
std::vector<std::string> names(const Table& t) {
  std::vector<std::string> v;
  for (const auto& e : t) v.emplace_back(e.name);
  return v;
}

// pointer: the config field that names the component
template <class Table>
const auto& find(const Table& t, const std::string& name, const char* pointer) {
  for (const auto& e : t)
    if (name == e.name) return e;
  const auto all = names(t);
  throw ConfigError(std::string(pointer) + ": unknown value \"" + name + "\"" + did_you_mean_suffix(name, all) +
                    "; choose one of: " + join_names(all));
}

}  // namespace

std::span<const PlantEntry> plant_table() { return kPlants; }
std::span<const EstimatorEntry> estimator_table() { return kEstimators; }
std::span<const UpdaterEntry> updater_table() { return kUpdaters; }

const PlantEntry& find_plant(const std::string& name) { return find(kPlants, name, "/plant/name"); }
const EstimatorEntry& find_estimator(const std::string& name) { return find(kEstimators, name, "/estimator/method"); }
const UpdaterEntry& find_updater(const std::string& name) { return find(kUpdaters, name, "/updater/name"); }

std::vector<std::string> plant_names() { return names(kPlants); }
std::vector<std::string> estimator_names() { return names(kEstimators); }
std::vector<std::string> updater_names() { return names(kUpdaters); }
ComponentNames component_names() {
  return {{"plant", plant_names()}, {"estimator", estimator_names()}, {"updater", updater_names()}};
}
std::string names_or(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i == 0 ? "" : i + 1 == v.size() ? " or " : ", ") + v[i];
  return s;
}

std::unique_ptr<Plant> make_plant(const Config& cfg) { return find_plant(cfg.plant.name).make(cfg); }

ParamLayout param_layout(const Config& cfg, const Plant& plant) {
  ParamLayout l;
  l.state_dim = plant.spec().state_dim();
  l.action_dim = plant.spec().action_dim();
  l.learn_sigma = cfg.policy.learn_sigma && find_estimator(cfg.estimator.method).stochastic;
  return l;
}

std::unique_ptr<Estimator> make_estimator(const Config& cfg, const ParamLayout& layout) {
  return find_estimator(cfg.estimator.method).make(cfg, layout);
}

std::unique_ptr<Method> make_method(const Config& cfg, const ParamLayout& layout) {
  return make_gradient_method(make_estimator(cfg, layout), find_updater(cfg.updater.name).make(cfg, layout), layout,
                              cfg.policy.sigma_min);
}

int episodes_per_update(const Config& cfg, const ParamLayout& layout) {
  return find_estimator(cfg.estimator.method).episodes(cfg, layout);
}

void resolve(Config& cfg) {
  if (cfg.updater.lr) return;
  for (const auto& e : kEstimators)
    if (cfg.estimator.method == e.name) cfg.updater.lr = e.default_lr;
}

void validate(Config& cfg, Use use) {
  validate_fields(cfg);
  const PlantEntry& plant_row = find_plant(cfg.plant.name);
  const EstimatorEntry& estimator_row = find_estimator(cfg.estimator.method);
  const UpdaterEntry& updater_row = find_updater(cfg.updater.name);
  if (plant_row.validate) plant_row.validate(cfg);
  const auto plant = plant_row.make(cfg);
  const ParamLayout layout = param_layout(cfg, *plant);
  // every initial-controller vector has one entry per gain of this plant
  const auto check_size = [&](const char* key, const std::vector<double>& v) {
    if (v.size() != layout.gains())
      throw ConfigError(std::string("/init/") + key + ": expected " + std::to_string(layout.gains()) +
                        " numbers (the gains of plant " + cfg.plant.name + ": " + std::to_string(layout.action_dim) +
                        " action x " + std::to_string(layout.state_dim) + " states), got " + std::to_string(v.size()));
  };
  check_size("low", cfg.init.low);
  check_size("high", cfg.init.high);
  check_size("gains", cfg.init.gains);
  check_size("stab_low", cfg.init.stab_low);
  check_size("stab_high", cfg.init.stab_high);
  if (estimator_row.validate) estimator_row.validate(cfg, layout);
  if (updater_row.validate) updater_row.validate(cfg);
  // a recorded step holds the state after it, the sampled and the applied action, and the reward
  const double doubles_per_step = static_cast<double>(layout.state_dim + 2 * layout.action_dim + 1);
  validate_protocol(cfg, estimator_row.episodes(cfg, layout), estimator_row.episodes_key(cfg, layout), doubles_per_step,
                    use);
}

std::string config_reference_markdown() { return config_reference_markdown(component_names()); }

}  // namespace pgbench
