#pragma once
// Strict JSON loading of Config: unknown keys (with "did you mean"), wrong types, non-finite and
// out-of-range numbers are rejected with a ConfigError naming the field by its JSON pointer.
// Precedence: defaults < preset file < --set key=value < dedicated flags (applied by the caller,
// who then calls the registry's validate()).
#include <map>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "core/json.hpp"
#include "core/text.hpp"

namespace pgbench {

// The fully resolved config as JSON, in describe() order.
Json to_json(const Config& cfg);

// Applies the keys present in `j` onto `cfg`; `source` prefixes error messages.
void apply_json(const Json& j, Config& cfg, const std::string& source);

// Parses JSON text; a syntax error names the line and column.
Json parse_json_text(const std::string& text, const std::string& source);
Json read_json_file(const std::string& path);

// Applies one `path=value` override, path dotted (plant.noise_level) or a JSON pointer
// (/plant/noise_level). The value is read as JSON when it parses (numbers, true, null, [..]),
// otherwise as a string.
void apply_set(const std::string& assignment, Config& cfg);

// What a config is used for: learning runs (train, sweep) must also be able to honour their
// schedule of updates and evaluations and hold their curves; commands on a fixed controller
// (evaluate, simulate, estimate, config) only need the fields and the recorded batch.
enum class Use { kLearning, kFixedController };

// The checks of the fields alone: ranges, array sizes that must agree, cross-field rules of the
// core sections. The registry's validate() (registry/registry.hpp) runs these, then every
// component's own checks and the protocol's. Throws ConfigError.
void validate_fields(Config& cfg);

// The protocol's checks for `per_update` training episodes per update (named by `per_key` in
// messages) and a recorded batch of `recorded_doubles_per_step` doubles per episode step.
void validate_protocol(const Config& cfg, int per_update, const std::string& per_key, double recorded_doubles_per_step,
                       Use use);

// Limits that keep a config from allocating blindly (validate_protocol() enforces them).
inline constexpr double kMaxCurveValues = 5e7;                 // repeats x evaluation points
inline constexpr double kMaxRecordedBytes = 2.0 * (1u << 30);  // one recorded training batch

// Loads defaults < preset (if non-empty) < each --set, without validating.
Config load_config(const std::string& preset_path, const std::vector<std::string>& sets);

// The registered names of each component kind ("plant", "estimator", "updater"), for the
// reference's "allowed" column.
using ComponentNames = std::map<std::string, std::vector<std::string>>;
// Markdown reference of every key (docs/presets.md); the registry passes its names.
std::string config_reference_markdown(const ComponentNames& names);

}  // namespace pgbench
