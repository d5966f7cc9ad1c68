#pragma once
// The tables of components: plants, methods (of two kinds) and update rules. Each row carries
// everything specific to its component: its name, a one-line description, its factory, its
// defaults that depend on it (gd's learning rate for an estimator), the training episodes of
// one update, and its own validation. Nothing registers itself; resolve(), validate(), the help
// texts, `pgbench list`, docs/presets.md and the tests read these tables, so adding a component
// is a file, a row here, a test and a preset (docs/extending.md). Rows name their fields
// (designated initialisers), in the order the structs below declare them.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "config/core_config.hpp"
#include "config/load.hpp"
#include "config/section.hpp"
#include "estimators/estimator.hpp"
#include "methods/method.hpp"
#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"
#include "registry/run_config.hpp"
#include "updaters/updater.hpp"

namespace pgbench {

struct PlantEntry {
  const char* name;
  const char* description;
  Section (*defaults)();  // its settings, the section /plant when plant.name is this name
  InitConfig (*init)();   // the initial controllers when this plant is chosen (a preset's init comes after)
  std::unique_ptr<Plant> (*make)(const Config&);
  // The plant's cross-field checks (ConfigError naming the field); nullptr: none.
  void (*validate)(const Config&);
};
struct UpdaterEntry {
  const char* name;
  const char* description;
  const char* section;  // its settings as /updater/<section> (nullptr: none; rows may share one)
  const char* section_doc;
  Section (*defaults)();
  bool uses_lr;  // whether updater.lr applies (the sweep's lr column, train's --lr warning)
  std::unique_ptr<Updater> (*make)(const Config&, const ParamLayout&);
  void (*validate)(const Config&);  // nullptr: none
  // Its name in an earlier version, if it was renamed: read in result files (the echo is
  // upgraded, its settings then at /updater/<former name with '_' for '-'>), refused with a
  // hint in a new config.
  const char* former_name = nullptr;
};

// What kind of method a row is: the command line and the tables ask (an updater applies or
// not); the learning loop never does (it drives every Method alike).
enum class MethodKind {
  kGradient,      // a gradient estimator, combined with the update rule updater.name
  kDirectSearch,  // its own search state over the gains (PGPE, ARS, CMA-ES, SNES); /updater does not apply
  kExternal,      // a program outside pgbench, over the JSON-lines protocol (methods/external.hpp); no /updater
};

// One method of estimator.method, of either kind, in one table.
struct MethodEntry {
  const char* name;
  const char* description;
  MethodKind kind;
  const char* section;  // its settings as /estimator/<section> (nullptr: none; rows may share one)
  const char* section_doc;
  Section (*defaults)();
  // Training episodes of one estimate or generation, and what sets that number for messages,
  // e.g. "/protocol/episodes_per_update (10)".
  int (*episodes)(const Config&, const ParamLayout&);
  std::string (*episodes_key)(const Config&, const ParamLayout&);
  void (*validate)(const Config&, const ParamLayout&);  // its own checks; nullptr: none
  // kGradient: gd's learning rate when updater.lr is null (the paper's rate), whether it uses
  // the Gaussian policy (and can learn sigma), and its estimator (make_method combines it with
  // the updater)
  double default_lr = 0.0;
  bool stochastic = false;
  std::unique_ptr<Estimator> (*make_estimator)(const Config&, const ParamLayout&) = nullptr;
  // A regression estimator (eNAC, FD's regression): the unknowns of its least-squares fit per
  // estimate (0: not a regression in this config). validate() refuses, for a learning run or an
  // estimate, fewer episodes per estimate than unknowns + 1 (at least one residual degree of
  // freedom); nullptr: not a regression.
  int (*unknowns)(const Config&, const ParamLayout&) = nullptr;
  // kDirectSearch: the method itself, and the bytes its state holds at once beyond the
  // rollout's batch (the covariance and candidates of CMA-ES): validate() refuses a config whose
  // estimate exceeds kMaxMethodBytes before it runs; nullptr: small (a few vectors of the gains' size)
  std::unique_ptr<Method> (*make)(const Config&, const ParamLayout&) = nullptr;
  double (*state_bytes)(const Config&, const ParamLayout&) = nullptr;
  // An echo of an earlier version whose settings of this method meant something else, rewritten
  // as this version echoes what it ran (io/result_file reads every echo through every row's);
  // nullptr: its section never changed meaning.
  void (*upgrade_echo)(Json& echo) = nullptr;

  bool uses_updater() const { return kind == MethodKind::kGradient; }
  // "gradient" or "direct search", for lists
  const char* kind_text() const {
    return kind == MethodKind::kGradient ? "gradient" : kind == MethodKind::kExternal ? "external" : "direct search";
  }
};

// The largest method state validate() lets a run allocate (MethodEntry::state_bytes).
inline constexpr double kMaxMethodBytes = 2.0 * (1u << 30);

std::span<const PlantEntry> plant_table();
std::span<const MethodEntry> method_table();
std::span<const UpdaterEntry> updater_table();

// Look-ups by name; an unknown name throws ConfigError naming the field, with "did you mean".
const PlantEntry& find_plant(const std::string& name);
const MethodEntry& find_method(const std::string& name);
// The gradient method of that name (ConfigError when it names a direct-search method or none).
const MethodEntry& find_estimator(const std::string& name);
// The direct-search method of that name; nullptr when it names none (e.g. a gradient method).
const MethodEntry* find_search_method(const std::string& name);
// Whether estimator.method names a gradient method (combined with /updater).
bool is_gradient_method(const Config& cfg);
// "vpg-rprop" for a gradient estimator with its updater, the method's name otherwise.
std::string method_label(const Config& cfg);
// The updater column of a CSV: the updater's name, "none" for a direct-search method.
std::string updater_column(const Config& cfg);
// Whether the dotted key means something for this config's method: /estimator/<section>/...
// only for a method of that section, /updater/... only for a gradient method (its own
// section's keys, and updater.lr, only for an updater that has them). Other keys: true.
bool key_applies(const Config& cfg, const std::string& dotted_key);
const UpdaterEntry& find_updater(const std::string& name);

// The names of a table, and "a, b or c" for help texts.
std::vector<std::string> plant_names();
// every name estimator.method takes, in table order; those of one kind
std::vector<std::string> method_names();
std::vector<std::string> estimator_names();  // the gradient methods
std::vector<std::string> search_method_names();
std::vector<std::string> updater_names();
ComponentNames component_names();
std::string names_or(const std::vector<std::string>& names);
// "fd (gradient), ..., snes (direct search)": every method with its kind, for help texts
std::string methods_with_kinds();

std::unique_ptr<Plant> make_plant(const Config& cfg);
// The policy's parameter layout on this plant: its dimensions, and sigma when it is learned
// (policy.learn_sigma with a stochastic estimator).
ParamLayout param_layout(const Config& cfg, const Plant& plant);
// The configured method: a direct-search method's row, or for an estimator name the estimator
// and the updater as one GradientMethod.
std::unique_ptr<Method> make_method(const Config& cfg, const ParamLayout& layout);
std::unique_ptr<Estimator> make_estimator(const Config& cfg, const ParamLayout& layout);
// Training episodes of one update of the configured method.
int episodes_per_update(const Config& cfg, const ParamLayout& layout);

// The initial controllers' vectors (/init/<key>), and whether an init.kind reads one (the others
// decide nothing in that run).
struct InitVector {
  const char* key;
  std::vector<double> InitConfig::*field;
};
std::span<const InitVector> init_vectors();
bool init_kind_reads(const std::string& kind, const std::string& key);

// Fills fields whose default depends on the components (updater.lr from the estimator's row).
void resolve(Config& cfg);
// Every check: the fields (validate_fields), the component names, each component's own rules,
// the initial controllers' sizes against the plant, and the protocol. Throws ConfigError.
void validate(Config& cfg, Use use = Use::kLearning);

// docs/presets.md: every key, with the registered names.
std::string config_reference_markdown();

}  // namespace pgbench
