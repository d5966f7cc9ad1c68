#pragma once
// The core of every setting of pgbench: the sections every run has (policy, initial
// controllers, protocol) and the names of the chosen components, as plain structs with
// defaults. Each component's own settings live in the component's file as a Section; the full
// Config, core plus every component's section, is assembled by the registry
// (registry/run_config.hpp). Defaults are the paper's values; each field's unit and meaning is
// stated once, in its describe(), which drives JSON loading, echoing, validation and the
// generated preset reference (docs/presets.md).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "config/section.hpp"
#include "config/visitor.hpp"

namespace pgbench {

struct PlantChoice {
  std::string name = "cartpole";  // registry name of the plant
  Section params;                 // the named plant's own settings (its registry row's section)
  std::string params_of;          // the plant `params` belong to (a new name gets its defaults)
};

struct PolicyConfig {
  double sigma = 1.0;        // action units, std of the Gaussian exploration (sigma^2 = 1 in the paper)
  bool learn_sigma = false;  // VPG/eNAC: also learn sigma as a parameter after the gains
  double sigma_min = 0.05;   // action units, floor for a learned sigma
};

struct EstimatorChoice {
  std::string method = "vpg";          // registry name: fd | vpg | enac
  std::string scale = "episode_mean";  // episode_mean | sum | step_mean (gradient scaling)
};

struct UpdaterChoice {
  std::string name = "rprop";  // registry name: gd | rprop | irprop- | irprop+
  std::optional<double> lr;    // gd step size; null: the estimator's rate (its registry row)
};

struct InitConfig {
  std::string kind = "random_stabilising";  // random_stabilising | zero | uniform | fixed
  // Every vector init.kind reads has one entry per gain (action_dim x state_dim, row-major),
  // checked against the plant. Their defaults are the chosen plant's, declared in the plant's own
  // file and brought by its registry row (PlantEntry::init): none here.
  std::vector<double> low;        // uniform: lower corner
  std::vector<double> high;       // uniform: upper corner
  std::vector<double> gains;      // fixed: the gains
  std::vector<double> stab_low;   // random_stabilising: lower corner of the proposal box, redrawn
  std::vector<double> stab_high;  // until the linearised closed loop is stable; upper corner
};

struct ProtocolConfig {
  int episodes = 50000;          // training episodes per repeat
  int episodes_per_update = 10;  // training episodes per gradient estimate and update
  int train_steps = 200;         // N of a training episode
  int eval_every = 50;           // training episodes between evaluations (and one at 0)
  int test_episodes = 50;        // episodes of one evaluation
  int test_steps = 500;          // N of a test episode
  int repeats = 20;              // independent learning runs
  std::uint64_t seed = 1;        // root seed of every random stream
  // test returns whose first crossing the summaries give; empty: the plant's own (Plant::levels)
  std::vector<double> levels;
};

// A key that moved: its old JSON pointer (a leaf or a section) is still read, with a warning.
struct KeyAlias {
  const char* old_pointer;
  const char* new_pointer;
  const char* why;
};

// The core sections, and the one describe() of the whole tree (implemented by the registry's
// Config, which adds the components' sections).
class ConfigBase {
 public:
  PlantChoice plant;
  PolicyConfig policy;
  EstimatorChoice estimator;
  UpdaterChoice updater;
  InitConfig init;
  ProtocolConfig protocol;

  virtual ~ConfigBase() = default;
  virtual void describe(ConfigVisitor& v) = 0;
  // The keys that moved, read at their old places with a deprecation warning.
  virtual std::span<const KeyAlias> aliases() const { return {}; }

 protected:
  ConfigBase() = default;
  ConfigBase(const ConfigBase&) = default;
  ConfigBase& operator=(const ConfigBase&) = default;
  ConfigBase(ConfigBase&&) = default;
  ConfigBase& operator=(ConfigBase&&) = default;
};

// The components see the core sections through this name (they never see other components'
// sections).
using CoreConfig = ConfigBase;

inline void describe(PolicyConfig& c, ConfigVisitor& v) {
  v.field("sigma", c.sigma, "action units",
          "standard deviation of the Gaussian exploration of VPG and eNAC (the paper: variance 1)", Range::positive());
  v.flag("learn_sigma", c.learn_sigma,
         "VPG and eNAC also learn sigma as a fifth parameter (the open question of Section IV-B)");
  v.field("sigma_min", c.sigma_min, "action units", "lower bound for a learned sigma", Range::positive());
}

inline void describe(InitConfig& c, ConfigVisitor& v) {
  v.choice("kind", c.kind, {"random_stabilising", "zero", "uniform", "fixed"}, "initial controller of each repeat");
  v.vec("low", c.low, "gain units", "uniform: lower corner of the box", Range::any(), kGainList);
  v.vec("high", c.high, "gain units", "uniform: upper corner of the box", Range::any(), kGainList);
  v.vec("gains", c.gains, "gain units", "fixed: the initial gains", Range::any(), kGainList);
  v.vec("stab_low", c.stab_low, "gain units", "random_stabilising: lower corner of the proposal box", Range::any(),
        kGainList);
  v.vec("stab_high", c.stab_high, "gain units", "random_stabilising: upper corner of the proposal box", Range::any(),
        kGainList);
}

inline void describe(ProtocolConfig& c, ConfigVisitor& v) {
  v.field("episodes", c.episodes, "episodes", "training episodes per repeat", Range::non_negative());
  v.field("episodes_per_update", c.episodes_per_update, "episodes",
          "training episodes per gradient estimate and update", Range::closed(1, 1000000));
  v.field("train_steps", c.train_steps, "steps", "N of a training episode", Range::closed(1, 10000000));
  v.field("eval_every", c.eval_every, "episodes",
          "training episodes between evaluations of the noise-free controller (one also at episode 0)",
          Range::closed(1, 1000000000));
  v.field("test_episodes", c.test_episodes, "episodes",
          "episodes of one evaluation, from a fixed test set drawn once per repeat", Range::closed(1, 1000000));
  v.field("test_steps", c.test_steps, "steps", "N of a test episode", Range::closed(1, 10000000));
  v.field("repeats", c.repeats, "runs", "independent learning runs (seeds)", Range::closed(1, 100000));
  v.field("seed", c.seed, "1", "root seed; every random stream is derived from it", Range::any());
  v.vec("levels", c.levels, "return",
        "mean test returns whose first crossing the summaries give (absent: the plant's own levels, docs/methods.md)",
        Range::any(), kOptionalList);
}

}  // namespace pgbench
