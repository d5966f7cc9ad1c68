#pragma once
// Writing result files: atomically (a temporary file in the same folder, then rename), or to
// stdout for "-". Numbers are printed in their shortest exact (round-trip) form.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pgbench {

using Json = nlohmann::ordered_json;

// Writes `content` to `path` ("-" is stdout). Throws OutputError.
void write_output(const std::string& path, const std::string& content);
// Writes several outputs as one: every regular file goes to a temporary file first, devices
// and pipes are written next, and only then are the temporary files renamed into place. If
// any write fails, no regular file is replaced. Throws OutputError.
void write_outputs(const std::vector<std::pair<std::string, std::string>>& outputs);
// Fails early (OutputError) when `path` cannot be written, before any work is done.
void check_writable(const std::string& path);

std::string format_double(double x);   // shortest round-trip decimal; "nan"/"inf" spelled out
std::string dump_json(const Json& j);  // two-space indent, trailing newline
// One-line JSON text of a value for messages; invalid UTF-8 in strings becomes U+FFFD
// instead of throwing (user input can hold any bytes).
std::string compact_json(const Json& j);

// A JSON number, or null when x is not finite.
Json finite_or_null(double x);

}  // namespace pgbench
