#pragma once
// Shared pieces of the subcommands: config options, flag parsing, the command table.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "config/load.hpp"
#include "io/context.hpp"
#include "methods/method.hpp"
#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"
#include "registry/registry.hpp"
#include "registry/run_config.hpp"

namespace pgbench {
struct JobFailure;  // sweep/sweep.hpp
}

namespace pgbench::cli {

struct ConfigOptions {
  std::string preset;  // a file, or "-": standard input
  std::vector<std::string> sets;
  Json base;  // applied before the preset: the config of a result (`--from`); null: none
};

// The preset `path` names ("-": standard input, read once), refused with what it is when it is
// another kind of pgbench file (a result, a sweep or tune file: core/file_kind.hpp).
Json read_preset(const std::string& path);

// The default a dedicated flag shows in --help when it sets its config key only when given
// (`sub.count`): the value then comes from the preset, or the config's own default, so the
// variable's initial value would be a false default to show.
inline constexpr const char* kPresetDefault = "the preset's";

// --preset FILE and --set key=value (repeatable).
void add_config_options(CLI::App& app, ConfigOptions& o);

// defaults < preset < --set < dedicated flags (`apply_flags`), then resolve and validate.
Config build_config(const ConfigOptions& o, const std::function<void(Config&)>& apply_flags, Use use = Use::kLearning);

// A dedicated flag that sets a key of the config, e.g. --noise for /plant/noise_level: a plant
// without that key is a ConfigError naming the flag.
void set_key(Config& cfg, const std::string& pointer, const Json& value, const std::string& flag);

// "a,b,c" -> `count` finite numbers; ConfigError naming the flag and the expected count otherwise
// (`what` says what they are, e.g. "the gains of plant cartpole").
std::vector<double> parse_numbers(const std::string& text, const std::string& flag, std::size_t count,
                                  const std::string& what);
// --gains: one per gain of the layout (action_dim x state_dim, row-major).
Vec parse_gains(const std::string& text, const ParamLayout& layout, const std::string& plant);
// --state: one per state component.
State parse_state(const std::string& text, const PlantSpec& spec, const std::string& plant);

// The plant's state names as a CSV header, e.g. angle,angular_velocity,position,velocity.
std::string state_header(const PlantSpec& spec);
// CSV of start states with the header state_header(spec).
std::vector<State> read_starts_csv(const std::string& path, const PlantSpec& spec);

// A learned controller taken from a result file (`evaluate --from`, `simulate --from`): repeat K's
// final gains (and final offset, for ARS V2's affine controller) with the config it was learned
// with. Throws InputError (unreadable) or ConfigError (not a train result, no such repeat).
struct LearnedController {
  Vec gains, offset;
  Json config;
  int repeat = 0;
};
LearnedController read_learned(const std::string& file, int repeat);

// The controller flags evaluate and simulate share: --gains, --from FILE and --repeat K.
// `from_use` and `repeat_use` finish their help texts ("test ... on that repeat's test set").
struct ControllerOptions {
  std::string gains, from;
  int repeat = 0;
};
void add_controller_options(CLI::App& sub, ControllerOptions& o, const std::string& from_use,
                            const std::string& repeat_use);
// The controller's gains: --from's learned ones, else --gains parsed for the layout. ConfigError
// when a learned controller's gain count does not fit the plant.
Vec controller_gains(const ControllerOptions& o, const std::optional<LearnedController>& learned,
                     const ParamLayout& layout, const std::string& plant);
// The controller flags of evaluate and simulate: with --from FILE (not with --gains or
// --offset), the learned controller, whose config becomes `config.base`; otherwise nullopt, and
// --gains is required (UsageError naming `command` otherwise).
std::optional<LearnedController> learned_controller(const CLI::App& sub, const std::string& command,
                                                    const std::string& from, int repeat, ConfigOptions& config);

// A CLI11 check that a real-valued flag's text is a finite number ("nan", "inf", "1e999" are
// refused: one line, exit 2).
CLI::Validator finite_number();

// An external method's failed repeats, after the others finished: throws MethodFailed with one
// line per failed repeat ("COMMAND: repeat 3 failed: reply 5 (to ask): ...") and the exit code of
// the first (65: it broke the protocol, 69: its program could not be reached); nothing when none.
struct FailedRepeat {
  std::string where;  // "repeat 3", "job 4 (dean-ars) repeat 3"
  MethodFault fault;
};
void raise_failures(const std::string& command, const std::vector<FailedRepeat>& failed);
// The same for a sweep's failed jobs (sweep/sweep.hpp JobFailure: "job dean-ars/3"), with a last
// line saying that the `finished` others are kept in DIR/jobs and that the same command runs the
// failed ones again.
void raise_job_failures(const std::string& command, const std::vector<JobFailure>& failed, std::size_t finished,
                        const std::filesystem::path& dir);

void set_argv(int argc, char** argv);
RunContext make_context(int threads);
// Adds the program of cfg's external method to the context (command, script and its hash), once.
void record_external(RunContext& ctx, const Config& cfg);

struct Command {
  const char* name;
  const char* description;
  void (*setup)(CLI::App& sub);
  const char* examples;  // the footer of its --help: 1-3 command lines, one per line
};
// The subcommands, in --help order.
std::span<const Command> commands();

void setup_simulate(CLI::App& sub);
void setup_evaluate(CLI::App& sub);
void setup_train(CLI::App& sub);
void setup_estimate(CLI::App& sub);
void setup_sweep(CLI::App& sub);
void setup_merge(CLI::App& sub);
void setup_tune(CLI::App& sub);
void setup_report(CLI::App& sub);
void setup_compare(CLI::App& sub);
void setup_validate(CLI::App& sub);
void setup_config(CLI::App& sub);
void setup_list(CLI::App& sub);
void setup_optimum(CLI::App& sub);

}  // namespace pgbench::cli
