#include "registry/registry.hpp"

#include <array>

#include "core/error.hpp"
#include "core/text.hpp"
#include "estimators/enac.hpp"
#include "estimators/fd.hpp"
#include "estimators/vpg.hpp"
#include "plant/cart_pole.hpp"
#include "updaters/gd.hpp"
#include "updaters/rprop.hpp"

namespace pgbench {
namespace {

// --- the registry: one row per component ---------------------------------------------------
// A row's functions unpack the component's own section from the Config and call the factory
// and checks of the component's file.
constexpr std::array kPlants{
    PlantEntry{"cartpole", "cart-pole of Appendix VI, RK4; noisy when plant.noise_level > 0",
               [] { return Section::of<CartPoleConfig>(); },
               [](const Config& c) -> std::unique_ptr<Plant> {
                 return std::make_unique<CartPole>(c.plant_params<CartPoleConfig>());
               },
               [](const Config& c) { validate_cart_pole(c.plant_params<CartPoleConfig>()); }},
};

// the likelihood-ratio estimators take protocol.episodes_per_update episodes
int per_update_episodes(const Config& c, const ParamLayout&) { return c.protocol.episodes_per_update; }
std::string per_update_key(const Config& c, const ParamLayout&) {
  return "/protocol/episodes_per_update (" + std::to_string(c.protocol.episodes_per_update) + ")";
}

constexpr std::array kEstimators{
    EstimatorEntry{
        "fd", "finite differences with a deterministic policy (eq. 3 or the per-parameter pseudocode)", "fd",
        "finite differences", [] { return Section::of<FdConfig>(); }, 0.001, false,
        [](const Config& c, const ParamLayout& l) { return make_fd_estimator(c, c.section<FdConfig>("fd"), l); },
        [](const Config& c, const ParamLayout& l) { return fd_episodes_per_estimate(c, c.section<FdConfig>("fd"), l); },
        [](const Config& c, const ParamLayout& l) { return fd_episodes_key(c, c.section<FdConfig>("fd"), l); },
        [](const Config& c, const ParamLayout&) { validate_fd(c, c.section<FdConfig>("fd")); }},
    EstimatorEntry{
        "vpg", "'vanilla' likelihood-ratio gradient with the optimal time-dependent baseline", "vpg",
        "'vanilla' policy gradient", [] { return Section::of<VpgConfig>(); }, 0.2, true,
        [](const Config& c, const ParamLayout& l) { return make_vpg_estimator(c, c.section<VpgConfig>("vpg"), l); },
        per_update_episodes, per_update_key, nullptr},
    EstimatorEntry{
        "enac", "episodic natural actor-critic: returns regressed on summed scores and a constant", "enac",
        "episodic natural actor-critic", [] { return Section::of<EnacConfig>(); }, 0.01, true,
        [](const Config& c, const ParamLayout& l) { return make_enac_estimator(c, c.section<EnacConfig>("enac"), l); },
        per_update_episodes, per_update_key, nullptr},
};

constexpr const char* kRpropDoc = "Rprop parameters (Section II-D), shared by its variants";
Section rprop_defaults() { return Section::of<RpropConfig>(); }
void validate_rprop_row(const Config& c) { validate_rprop(c.section<RpropConfig>("rprop")); }
constexpr std::array kUpdaters{
    UpdaterEntry{"gd", "gradient ascent with constant learning rate updater.lr", nullptr, nullptr, nullptr, true,
                 [](const Config& c, const ParamLayout& l) { return make_gd_updater(c, l); }, nullptr},
    UpdaterEntry{"rprop", "Rprop of Section II-D (sign-based steps, no backtracking)", "rprop", kRpropDoc,
                 rprop_defaults, false,
                 [](const Config& c, const ParamLayout& l) {
                   return make_rprop_updater(c, c.section<RpropConfig>("rprop"), l, "rprop");
                 },
                 validate_rprop_row},
    UpdaterEntry{"irprop-", "iRprop- (Igel & Huesken): no step and no adaptation after a sign change", "rprop",
                 kRpropDoc, rprop_defaults, false,
                 [](const Config& c, const ParamLayout& l) {
                   return make_rprop_updater(c, c.section<RpropConfig>("rprop"), l, "irprop-");
                 },
                 validate_rprop_row},
    UpdaterEntry{"irprop+", "iRprop+ (Igel & Huesken): as iRprop-, and undo the last step if J got worse", "rprop",
                 kRpropDoc, rprop_defaults, false,
                 [](const Config& c, const ParamLayout& l) {
                   return make_rprop_updater(c, c.section<RpropConfig>("rprop"), l, "irprop+");
                 },
                 validate_rprop_row},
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

std::string config_reference_markdown() {
  // the whole tree with the first plant, then the section /plant of every other plant
  std::string md;
  for (const auto& p : kPlants) {
    Config cfg;
    cfg.select_plant(p.name);
    md += config_reference_markdown(cfg, component_names(), &p == &kPlants.front() ? "" : "/plant");
  }
  return md;
}

}  // namespace pgbench
