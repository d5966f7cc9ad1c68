#pragma once
// Shared pieces of the subcommands: config options, flag parsing, the command table.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "config/load.hpp"
#include "io/context.hpp"
#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench::cli {

struct ConfigOptions {
  std::string preset;
  std::vector<std::string> sets;
};

// --preset FILE and --set key=value (repeatable).
void add_config_options(CLI::App& app, ConfigOptions& o);

// defaults < preset < --set < dedicated flags (`apply_flags`), then resolve and validate.
Config build_config(const ConfigOptions& o, const std::function<void(Config&)>& apply_flags, Use use = Use::kLearning);

// "a,b,c,d" -> 4 numbers; ConfigError naming the flag otherwise.
std::array<double, 4> parse_four(const std::string& text, const std::string& flag);
Vec4 parse_gains(const std::string& text);

// CSV with header angle,angular_velocity,position,velocity.
std::vector<State> read_starts_csv(const std::string& path);

void set_argv(int argc, char** argv);
RunContext make_context(int threads);

struct Command {
  const char* name;
  const char* description;
  void (*setup)(CLI::App& sub);
};
// The subcommands, in --help order.
std::span<const Command> commands();

void setup_simulate(CLI::App& sub);
void setup_evaluate(CLI::App& sub);
void setup_train(CLI::App& sub);
void setup_estimate(CLI::App& sub);
void setup_sweep(CLI::App& sub);
void setup_merge(CLI::App& sub);
void setup_report(CLI::App& sub);
void setup_compare(CLI::App& sub);
void setup_validate(CLI::App& sub);
void setup_config(CLI::App& sub);
void setup_list(CLI::App& sub);

}  // namespace pgbench::cli
