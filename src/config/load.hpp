#pragma once
// Strict JSON loading of Config: unknown keys (with "did you mean"), wrong types, non-finite and
// out-of-range numbers are rejected with a ConfigError naming the field by its JSON pointer.
// Precedence: defaults < preset file < --set key=value < dedicated flags (applied by the caller,
// who then calls validate()).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/config.hpp"

namespace pgbench {

using Json = nlohmann::ordered_json;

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

// Range checks and cross-field checks; throws ConfigError.
// What a config is used for: learning runs (train, sweep) must also be able to honour their
// schedule of updates and evaluations and hold their curves; commands on a fixed controller
// (evaluate, simulate, estimate, config) only need the fields and the recorded batch.
enum class Use { kLearning, kFixedController };
void validate(Config& cfg, Use use = Use::kLearning);

// Training episodes one gradient estimate consumes: protocol.episodes_per_update, or 1 + 4K for
// FD's sequential variant.
int episodes_per_estimate(const Config& cfg);

// Limits that keep a config from allocating blindly (validate() enforces them).
inline constexpr double kMaxCurveValues = 5e7;                 // repeats x evaluation points
inline constexpr double kMaxRecordedBytes = 2.0 * (1u << 30);  // one recorded training batch

// Fills fields whose default depends on others (updater.lr from the method).
void resolve(Config& cfg);

// Loads defaults < preset (if non-empty) < each --set, without validating.
Config load_config(const std::string& preset_path, const std::vector<std::string>& sets);

// Markdown reference of every key (docs/presets.md).
std::string config_reference_markdown();

// Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b);
std::string did_you_mean(const std::string& key, const std::vector<std::string>& candidates);

}  // namespace pgbench
