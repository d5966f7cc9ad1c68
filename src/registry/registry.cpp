#include "registry/registry.hpp"

#include <array>

#include "core/error.hpp"
#include "core/text.hpp"
#include "estimators/enac.hpp"
#include "estimators/fd.hpp"
#include "estimators/reinforce.hpp"
#include "estimators/vpg.hpp"
#include "methods/ars.hpp"
#include "methods/cma_es_method.hpp"
#include "methods/external.hpp"
#include "methods/pgpe.hpp"
#include "methods/snes.hpp"
#include "plant/cart_pole.hpp"
#include "plant/double_pole.hpp"
#include "plant/lqr.hpp"
#include "updaters/adam.hpp"
#include "updaters/fisher_step.hpp"
#include "updaters/gd.hpp"
#include "updaters/rprop.hpp"

namespace pgbench {
namespace {

// --- the registry: one row per component ---------------------------------------------------
// A row's functions unpack the component's own section from the Config and call the factory
// and checks of the component's file.
constexpr std::array kPlants{
    PlantEntry{.name = "cartpole",
               .description = "cart-pole of Appendix VI, RK4; noisy when plant.noise_level > 0",
               .defaults = [] { return Section::of<CartPoleConfig>(); },
               .init = cart_pole_init,
               .make = [](const Config& c) -> std::unique_ptr<Plant> {
                 return std::make_unique<CartPole>(c.plant_params<CartPoleConfig>());
               },
               .validate = [](const Config& c) { validate_cart_pole(c.plant_params<CartPoleConfig>()); }},
    PlantEntry{.name = "lqr",
               .description =
                   "linear-quadratic regulator x' = Ax + Bu + w, reward -(x'Qx + u'Ru); exact J(K) (Dean et al. 2017)",
               .defaults = [] { return Section::of<LqrConfig>(); },
               .init = lqr_init,
               .make = [](const Config& c) -> std::unique_ptr<Plant> {
                 return std::make_unique<Lqr>(c.plant_params<LqrConfig>());
               },
               .validate = [](const Config& c) { validate_lqr(c.plant_params<LqrConfig>()); }},
    PlantEntry{.name = "doublepole",
               .description = "double pole on a cart (Wieland 1991; Gomez et al. 2008's parameters), RK4 at 0.01 s",
               .defaults = [] { return Section::of<DoublePoleConfig>(); },
               .init = double_pole_init,
               .make = [](const Config& c) -> std::unique_ptr<Plant> {
                 return std::make_unique<DoublePole>(c.plant_params<DoublePoleConfig>());
               },
               .validate = [](const Config& c) { validate_double_pole(c.plant_params<DoublePoleConfig>()); }},
};

// the likelihood-ratio estimators take protocol.episodes_per_update episodes
int per_update_episodes(const Config& c, const ParamLayout&) { return c.protocol.episodes_per_update; }
std::string per_update_key(const Config& c, const ParamLayout&) {
  return "/protocol/episodes_per_update (" + std::to_string(c.protocol.episodes_per_update) + ")";
}

// PGPE and ARS: protocol.episodes_per_update episodes, as pairs
constexpr const char* kArsDoc = "augmented random search (Mania, Guy & Recht 2018), shared by its variants";
Section ars_defaults() { return Section::of<ArsConfig>(); }
void validate_ars_row(const Config& c, const ParamLayout&) { validate_ars(c, c.section<ArsConfig>("ars")); }
template <const char* Variant>
std::unique_ptr<Method> make_ars_row(const Config& c, const ParamLayout& l) {
  return make_ars_method(c, c.section<ArsConfig>("ars"), l, Variant);
}
constexpr char kV1[] = "v1", kV1t[] = "v1t", kV2[] = "v2", kV2t[] = "v2t";
int cma_episodes(const Config& c, const ParamLayout& l) {
  return cma_es_episodes(c, c.section<CmaEsMethodConfig>("cmaes"), l);
}
std::string cma_episodes_key(const Config& c, const ParamLayout& l) {
  return cma_es_episodes_key(c, c.section<CmaEsMethodConfig>("cmaes"), l);
}

// a row of the ARS variants, which share their section
constexpr MethodEntry ars_row(const char* name, const char* description,
                              std::unique_ptr<Method> (*make)(const Config&, const ParamLayout&)) {
  return {.name = name,
          .description = description,
          .kind = MethodKind::kDirectSearch,
          .section = "ars",
          .section_doc = kArsDoc,
          .defaults = ars_defaults,
          .episodes = per_update_episodes,
          .episodes_key = per_update_key,
          .validate = validate_ars_row,
          .make = make,
          .state_bytes = nullptr};
}

// a likelihood-ratio gradient row (VPG, REINFORCE, eNAC): the stochastic policy, and
// protocol.episodes_per_update episodes per estimate
Section vpg_defaults() { return Section::of<VpgConfig>(); }
constexpr MethodEntry likelihood_ratio_row(const char* name, const char* description, const char* section,
                                           const char* section_doc, Section (*defaults)(), double default_lr,
                                           std::unique_ptr<Estimator> (*make)(const Config&, const ParamLayout&)) {
  return {.name = name,
          .description = description,
          .kind = MethodKind::kGradient,
          .section = section,
          .section_doc = section_doc,
          .defaults = defaults,
          .episodes = per_update_episodes,
          .episodes_key = per_update_key,
          .validate = nullptr,
          .default_lr = default_lr,
          .stochastic = true,
          .make_estimator = make};
}

// a row with the unknowns of its regression (MethodEntry::unknowns)
constexpr MethodEntry regression_row(MethodEntry row, int (*unknowns)(const Config&, const ParamLayout&)) {
  row.unknowns = unknowns;
  return row;
}

// every method of estimator.method: the gradient methods (an estimator with /updater), then the
// direct-search methods
constexpr std::array kMethods{
    MethodEntry{
        .name = "fd",
        .description = "finite differences with a deterministic policy (eq. 3 or the per-parameter pseudocode)",
        .kind = MethodKind::kGradient,
        .section = "fd",
        .section_doc = "finite differences",
        .defaults = [] { return Section::of<FdConfig>(); },
        .episodes = [](const Config& c,
                       const ParamLayout& l) { return fd_episodes_per_estimate(c, c.section<FdConfig>("fd"), l); },
        .episodes_key = [](const Config& c,
                           const ParamLayout& l) { return fd_episodes_key(c, c.section<FdConfig>("fd"), l); },
        .validate = nullptr,
        .default_lr = 0.001,
        .stochastic = false,
        .make_estimator = [](const Config& c,
                             const ParamLayout& l) { return make_fd_estimator(c, c.section<FdConfig>("fd"), l); },
        .unknowns = [](const Config& c, const ParamLayout& l) { return fd_unknowns(c.section<FdConfig>("fd"), l); }},
    likelihood_ratio_row(
        "vpg", "'vanilla' likelihood-ratio gradient with the optimal time-dependent baseline", "vpg",
        "'vanilla' policy gradient", vpg_defaults, 0.2,
        [](const Config& c, const ParamLayout& l) { return make_vpg_estimator(c, c.section<VpgConfig>("vpg"), l); }),
    likelihood_ratio_row("reinforce",
                         "REINFORCE (Williams 1992): episode returns with the optimal constant baseline per component",
                         "vpg", "'vanilla' policy gradient", vpg_defaults, 0.2,
                         [](const Config& c, const ParamLayout& l) {
                           return make_reinforce_estimator(c, c.section<VpgConfig>("vpg"), l);
                         }),
    regression_row(likelihood_ratio_row(
                       "enac",
                       "episodic natural actor-critic: returns regressed on summed scores and a "
                       "constant",
                       "enac", "episodic natural actor-critic", [] { return Section::of<EnacConfig>(); }, 0.01,
                       [](const Config& c, const ParamLayout& l) {
                         return make_enac_estimator(c, c.section<EnacConfig>("enac"), l);
                       }),
                   [](const Config&, const ParamLayout& l) { return enac_unknowns(l); }),
    MethodEntry{
        .name = "pgpe",
        .description = "PGPE (Sehnke et al. 2010): parameter-space exploration, symmetric sampling",
        .kind = MethodKind::kDirectSearch,
        .section = "pgpe",
        .section_doc = "PGPE, parameter-exploring policy gradients",
        .defaults = [] { return Section::of<PgpeConfig>(); },
        .episodes = per_update_episodes,
        .episodes_key = per_update_key,
        .validate = [](const Config& c, const ParamLayout&) { validate_pgpe(c, c.section<PgpeConfig>("pgpe")); },
        .make = [](const Config& c,
                   const ParamLayout& l) { return make_pgpe_method(c, c.section<PgpeConfig>("pgpe"), l); },
        .state_bytes = nullptr},
    ars_row("ars-v1", "ARS V1 (Mania et al. 2018): random search over the gains, all directions", make_ars_row<kV1>),
    ars_row("ars-v1t", "ARS V1-t: the top b directions only", make_ars_row<kV1t>),
    ars_row("ars-v2", "ARS V2: on states normalised by their running mean and std", make_ars_row<kV2>),
    ars_row("ars-v2t", "ARS V2-t: normalised states, the top b directions", make_ars_row<kV2t>),
    MethodEntry{
        .name = "cmaes",
        .description = "CMA-ES (Hansen's tutorial, 2016): full covariance; optional re-evaluation and uncertainty "
                       "handling (UH-CMA-ES)",
        .kind = MethodKind::kDirectSearch,
        .section = "cmaes",
        .section_doc = "CMA-ES, covariance matrix adaptation",
        .defaults = [] { return Section::of<CmaEsMethodConfig>(); },
        .episodes = cma_episodes,
        .episodes_key = cma_episodes_key,
        .validate = [](const Config& c,
                       const ParamLayout& l) { validate_cma_es(c, c.section<CmaEsMethodConfig>("cmaes"), l); },
        .make = [](const Config& c,
                   const ParamLayout& l) { return make_cma_es_method(c, c.section<CmaEsMethodConfig>("cmaes"), l); },
        .state_bytes =
            [](const Config& c, const ParamLayout& l) {
              return cma_es_state_bytes(c, c.section<CmaEsMethodConfig>("cmaes"), l);
            },
        .upgrade_echo = upgrade_cma_es_echo},
    MethodEntry{
        .name = "snes",
        .description = "SNES (Wierstra et al. 2014): separable natural evolution strategies, one episode per candidate",
        .kind = MethodKind::kDirectSearch,
        .section = "snes",
        .section_doc = "SNES, separable natural evolution strategies",
        .defaults = [] { return Section::of<SnesConfig>(); },
        .episodes = [](const Config& c,
                       const ParamLayout& l) { return snes_population(c, c.section<SnesConfig>("snes"), l.gains()); },
        .episodes_key =
            [](const Config& c, const ParamLayout& l) {
              return "/estimator/snes/population (lambda = " +
                     std::to_string(snes_population(c, c.section<SnesConfig>("snes"), l.gains())) + ")";
            },
        .validate = [](const Config& c, const ParamLayout& l) { validate_snes(c, c.section<SnesConfig>("snes"), l); },
        .make = [](const Config& c,
                   const ParamLayout& l) { return make_snes_method(c, c.section<SnesConfig>("snes"), l); },
        .state_bytes = nullptr},
    MethodEntry{.name = "external",
                .description = "a program of your own (estimator.external.command), over the JSON-lines protocol of "
                               "docs/external-methods.md",
                .kind = MethodKind::kExternal,
                .section = "external",
                .section_doc = "an external method: a program that proposes the candidates over JSON lines",
                .defaults = [] { return Section::of<ExternalConfig>(); },
                .episodes = per_update_episodes,
                .episodes_key = per_update_key,
                .validate = [](const Config& c,
                               const ParamLayout&) { validate_external(c.section<ExternalConfig>("external")); },
                .make =
                    [](const Config& c, const ParamLayout& l) {
                      return make_external_method(c, c.section<ExternalConfig>("external"), *make_plant(c), l);
                    },
                .state_bytes = nullptr}};

// the updaters that need the policy's scores (fisher-step)
void validate_needs_scores(const Config& c) {
  if (find_estimator(c.estimator.method).stochastic) return;
  std::vector<std::string> with_scores;
  for (const auto& e : kMethods)
    if (e.uses_updater() && e.stochastic) with_scores.emplace_back(e.name);
  throw ConfigError(
      "/updater/name: fisher-step measures steps in the Fisher metric of the stochastic policy; estimator " +
      c.estimator.method + " uses the deterministic one (choose " + names_or(with_scores) + ")");
}

constexpr const char* kRpropDoc = "Rprop parameters (Section II-D), shared by its variants";
Section rprop_defaults() { return Section::of<RpropConfig>(); }
void validate_rprop_row(const Config& c) { validate_rprop(c.section<RpropConfig>("rprop")); }
// a row of the Rprop variants, which share their section
template <const char* Variant>
constexpr UpdaterEntry rprop_row(const char* description) {
  return {
      .name = Variant,
      .description = description,
      .section = "rprop",
      .section_doc = kRpropDoc,
      .defaults = rprop_defaults,
      .uses_lr = false,
      .make = [](const Config& c,
                 const ParamLayout& l) { return make_rprop_updater(c, c.section<RpropConfig>("rprop"), l, Variant); },
      .validate = validate_rprop_row};
}
constexpr char kRprop[] = "rprop", kIrpropMinus[] = "irprop-", kIrpropPlus[] = "irprop+";

constexpr std::array kUpdaters{
    UpdaterEntry{.name = "gd",
                 .description = "gradient ascent with constant learning rate updater.lr",
                 .section = nullptr,
                 .section_doc = nullptr,
                 .defaults = nullptr,
                 .uses_lr = true,
                 .make = [](const Config& c, const ParamLayout& l) { return make_gd_updater(c, l); },
                 .validate = nullptr},
    rprop_row<kRprop>("Rprop of Section II-D (sign-based steps, no backtracking)"),
    rprop_row<kIrpropMinus>("iRprop- (Igel & Huesken): no step and no adaptation after a sign change"),
    rprop_row<kIrpropPlus>("iRprop+ (Igel & Huesken): as iRprop-, and undo the last step if J got worse"),
    UpdaterEntry{.name = "adam",
                 .description = "Adam (Kingma & Ba 2015): per-parameter steps from moment estimates",
                 .section = "adam",
                 .section_doc = "Adam (Kingma & Ba 2015)",
                 .defaults = [] { return Section::of<AdamConfig>(); },
                 .uses_lr = false,
                 .make = [](const Config& c,
                            const ParamLayout& l) { return make_adam_updater(c.section<AdamConfig>("adam"), l); },
                 .validate = nullptr},
    UpdaterEntry{.name = "fisher-step",
                 .description =
                     "a step of fixed length in the Fisher metric (the normalised natural step of Peters & Schaal "
                     "2008; a natural gradient step with eNAC only)",
                 .section = "fisher_step",
                 .section_doc = "a step of fixed Fisher length",
                 .defaults = [] { return Section::of<FisherStepConfig>(); },
                 .uses_lr = false,
                 .make =
                     [](const Config& c, const ParamLayout& l) {
                       return make_fisher_step_updater(c.section<FisherStepConfig>("fisher_step"), l);
                     },
                 .validate = validate_needs_scores,
                 .former_name = "natural"},  // until it was found to be a natural step only with eNAC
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
  if constexpr (requires { t[0].former_name; }) {
    for (const auto& e : t)
      if (e.former_name && name == e.former_name)
        throw ConfigError(std::string(pointer) + ": \"" + name + "\" is now \"" + e.name + "\"" +
                          (e.section
                               ? " (its settings " + std::string(pointer).substr(0, std::string(pointer).rfind('/')) +
                                     "/" + e.section + ")"
                               : std::string()) +
                          ": " + e.description);
  }
  const auto all = names(t);
  throw ConfigError(std::string(pointer) + ": unknown value \"" + name + "\"" + did_you_mean_suffix(name, all) +
                    "; choose one of: " + join_names(all));
}

}  // namespace

std::span<const PlantEntry> plant_table() { return kPlants; }
std::span<const MethodEntry> method_table() { return kMethods; }
std::span<const UpdaterEntry> updater_table() { return kUpdaters; }

const PlantEntry& find_plant(const std::string& name) { return find(kPlants, name, "/plant/name"); }
const MethodEntry& find_method(const std::string& name) { return find(kMethods, name, "/estimator/method"); }
const MethodEntry& find_estimator(const std::string& name) {
  const MethodEntry& m = find_method(name);
  if (!m.uses_updater())
    throw ConfigError(
        "/estimator/method: " + name +
        " is a direct-search method, not a gradient estimator; choose one of: " + join_names(estimator_names()));
  return m;
}
const MethodEntry* find_search_method(const std::string& name) {
  for (const auto& e : kMethods)
    if (name == e.name) return e.uses_updater() ? nullptr : &e;
  return nullptr;
}
bool is_gradient_method(const Config& cfg) { return find_method(cfg.estimator.method).uses_updater(); }
std::string method_label(const Config& cfg) {
  return is_gradient_method(cfg) ? cfg.estimator.method + "-" + cfg.updater.name : cfg.estimator.method;
}
const UpdaterEntry& find_updater(const std::string& name) { return find(kUpdaters, name, "/updater/name"); }
std::string updater_column(const Config& cfg) { return is_gradient_method(cfg) ? cfg.updater.name : "none"; }
bool key_applies(const Config& cfg, const std::string& dotted_key) {
  const auto under = [&](const std::string& section, std::string* sub) {
    if (dotted_key.rfind(section + ".", 0) != 0) return false;
    const std::string rest = dotted_key.substr(section.size() + 1);
    *sub = rest.find('.') == std::string::npos ? "" : rest.substr(0, rest.find('.'));
    return true;
  };
  std::string sub;
  if (under("estimator", &sub)) {
    if (sub.empty()) return true;  // estimator.method, estimator.scale, ...: the estimator's own
    const char* own = find_method(cfg.estimator.method).section;
    return own != nullptr && sub == own;
  }
  if (under("updater", &sub)) {
    if (dotted_key == "updater.name") return true;
    if (!is_gradient_method(cfg)) return false;
    const UpdaterEntry& u = find_updater(cfg.updater.name);
    if (dotted_key == "updater.lr") return u.uses_lr;
    return sub.empty() || (u.section != nullptr && sub == u.section);
  }
  return true;
}

std::vector<std::string> plant_names() { return names(kPlants); }
std::vector<std::string> updater_names() { return names(kUpdaters); }
std::vector<std::string> method_names() { return names(kMethods); }
std::vector<std::string> estimator_names() {
  std::vector<std::string> v;
  for (const auto& m : kMethods)
    if (m.uses_updater()) v.emplace_back(m.name);
  return v;
}
std::vector<std::string> search_method_names() {
  std::vector<std::string> v;
  for (const auto& m : kMethods)
    if (!m.uses_updater()) v.emplace_back(m.name);
  return v;
}
ComponentNames component_names() {
  return {{"plant", plant_names()}, {"estimator", method_names()}, {"updater", updater_names()}};
}
std::string names_or(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i == 0 ? "" : i + 1 == v.size() ? " or " : ", ") + v[i];
  return s;
}

std::string methods_with_kinds() {
  std::string s;
  for (const auto& m : kMethods) s += (s.empty() ? "" : ", ") + std::string(m.name) + " (" + m.kind_text() + ")";
  return s;
}

std::unique_ptr<Plant> make_plant(const Config& cfg) { return find_plant(cfg.plant.name).make(cfg); }

ParamLayout param_layout(const Config& cfg, const Plant& plant) {
  ParamLayout l;
  l.state_dim = plant.spec().state_dim();
  l.action_dim = plant.spec().action_dim();
  l.learn_sigma = cfg.policy.learn_sigma && is_gradient_method(cfg) && find_estimator(cfg.estimator.method).stochastic;
  return l;
}

std::unique_ptr<Estimator> make_estimator(const Config& cfg, const ParamLayout& layout) {
  return find_estimator(cfg.estimator.method).make_estimator(cfg, layout);
}

std::unique_ptr<Method> make_method(const Config& cfg, const ParamLayout& layout) {
  const MethodEntry& m = find_method(cfg.estimator.method);
  if (!m.uses_updater()) return m.make(cfg, layout);
  return make_gradient_method(m.make_estimator(cfg, layout), find_updater(cfg.updater.name).make(cfg, layout), layout,
                              cfg.policy.sigma, cfg.policy.sigma_min);
}

int episodes_per_update(const Config& cfg, const ParamLayout& layout) {
  return find_method(cfg.estimator.method).episodes(cfg, layout);
}

void resolve(Config& cfg) {
  if (cfg.updater.lr) return;
  for (const auto& e : kMethods)
    if (cfg.estimator.method == e.name && e.uses_updater()) cfg.updater.lr = e.default_lr;
}

constexpr std::array kInitVectors{
    InitVector{"low", &InitConfig::low},
    InitVector{"high", &InitConfig::high},
    InitVector{"gains", &InitConfig::gains},
    InitVector{"stab_low", &InitConfig::stab_low},
    InitVector{"stab_high", &InitConfig::stab_high},
};

std::span<const InitVector> init_vectors() { return kInitVectors; }

bool init_kind_reads(const std::string& kind, const std::string& key) {
  if (kind == "uniform") return key == "low" || key == "high";
  if (kind == "fixed") return key == "gains";
  if (kind == "random_stabilising") return key == "stab_low" || key == "stab_high";
  return false;  // zero
}

void validate(Config& cfg, Use use) {
  validate_fields(cfg);
  const PlantEntry& plant_row = find_plant(cfg.plant.name);
  const MethodEntry& method_row = find_method(cfg.estimator.method);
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
  // the vectors the initial-controller kind reads, and any other that differs from the plant's
  // defaults (its own file's, PlantEntry::init), have the plant's shape
  const InitConfig plain = plant_row.init();
  const auto check_if = [&](const char* key, const std::vector<double>& v, const std::vector<double>& def, bool read) {
    // a vector the kind reads but the user never set: the plant has no default of its shape
    if (read && v == def && v.size() != layout.gains())
      throw ConfigError(std::string("/init/") + key + ": init.kind=" + cfg.init.kind + " reads /init/" + key +
                        ", and plant " + cfg.plant.name + " has no default for it: set it (" +
                        std::to_string(layout.gains()) + " numbers, " + std::to_string(layout.action_dim) +
                        " action x " + std::to_string(layout.state_dim) + " states)");
    if (read || v != def) check_size(key, v);
  };
  for (const InitVector& iv : kInitVectors)
    check_if(iv.key, cfg.init.*iv.field, plain.*iv.field, init_kind_reads(cfg.init.kind, iv.key));
  if (method_row.validate) method_row.validate(cfg, layout);
  if (method_row.unknowns && (use == Use::kLearning || use == Use::kEstimate)) {
    const int unknowns = method_row.unknowns(cfg, layout), episodes = method_row.episodes(cfg, layout);
    if (unknowns > 0 && episodes < unknowns + 1)
      throw ConfigError(method_row.episodes_key(cfg, layout) + ": " + cfg.estimator.method + "'s regression fits " +
                        std::to_string(unknowns) + " unknowns per estimate, so it needs at least " +
                        std::to_string(unknowns + 1) + " episodes (a residual degree of freedom), got " +
                        std::to_string(episodes) + " (pgbench's presets give it at least twice its unknowns, " +
                        std::to_string(2 * unknowns) + ")");
  }
  if (method_row.uses_updater()) {
    if (updater_row.validate) updater_row.validate(cfg);
  } else if (method_row.state_bytes) {  // the updater does not apply
    if (const double bytes = method_row.state_bytes(cfg, layout); bytes > kMaxMethodBytes)
      throw ConfigError("/estimator/method: " + cfg.estimator.method + " would hold " +
                        std::to_string(static_cast<long long>(bytes / (1 << 20))) + " MiB of state for " +
                        std::to_string(layout.size()) + " parameters, more than the " +
                        std::to_string(static_cast<long long>(kMaxMethodBytes / (1 << 20))) +
                        " MiB allowed (a smaller population or fewer gains)");
  }
  // a recorded step holds the state after it, the sampled and the applied action, and the reward
  const double doubles_per_step = static_cast<double>(layout.state_dim + 2 * layout.action_dim + 1);
  validate_protocol(cfg, method_row.episodes(cfg, layout), method_row.episodes_key(cfg, layout), doubles_per_step, use);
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
