#pragma once
// JSON and number text for results and messages: one ordered JSON type, numbers in their
// shortest exact (round-trip) form.
#include <nlohmann/json.hpp>
#include <string>

namespace pgbench {

using Json = nlohmann::ordered_json;

std::string format_double(double x);   // shortest round-trip decimal; "nan"/"inf" spelled out
std::string dump_json(const Json& j);  // two-space indent, trailing newline
// One-line JSON text of a value for messages; invalid UTF-8 in strings becomes U+FFFD
// instead of throwing (user input can hold any bytes).
std::string compact_json(const Json& j);

// A JSON number, or null when x is not finite.
Json finite_or_null(double x);

}  // namespace pgbench
