#pragma once
// JSON and number text for results and messages: one ordered JSON type, numbers in their
// shortest exact (round-trip) form.
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace pgbench {

using Json = nlohmann::ordered_json;

std::string format_double(double x);  // shortest round-trip decimal; "nan"/"inf" spelled out
// Two-space indent, an array of scalars on one line, trailing newline.
std::string dump_json(const Json& j);
// dump_json(j)'s bytes in pieces, so that a long array need not be held whole: the top-level key
// `key` of the object j (any placeholder value there, for its place) is written as an array of
// `count` objects, element(i) made one at a time; each piece goes to `sink` as soon as it is done.
void dump_json_streamed(const Json& j, const std::string& key, std::size_t count,
                        const std::function<Json(std::size_t)>& element,
                        const std::function<void(const std::string&)>& sink);
// One-line JSON text of a value for messages; invalid UTF-8 in strings becomes U+FFFD
// instead of throwing (user input can hold any bytes).
std::string compact_json(const Json& j);

// A JSON number, or null when x is not finite.
Json finite_or_null(double x);

// The leaves of a JSON object tree (the values that are not objects) as (path, value), in
// document order. A path joins the keys with `sep`: "." gives "plant.noise_level", "/" gives
// the JSON pointer "/plant/noise_level".
std::vector<std::pair<std::string, const Json*>> json_leaves(const Json& j, const std::string& sep);
// The paths whose leaf is not the same in every document (another value, or absent from some),
// in the order in which they first appear over `docs` (the sweep's swept keys, the tuning's
// tuned key).
std::vector<std::string> differing_leaves(const std::vector<const Json*>& docs, const std::string& sep);

}  // namespace pgbench
