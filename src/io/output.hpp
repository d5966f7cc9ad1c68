#pragma once
// Writing result files: atomically (a temporary file in the same folder, then rename), or to
// stdout for "-". Numbers are printed in their shortest exact (round-trip) form (core/json.hpp).
#include <string>
#include <utility>
#include <vector>

#include "core/json.hpp"

namespace pgbench {

// Writes `content` to `path` ("-" is stdout). Throws OutputError.
void write_output(const std::string& path, const std::string& content);
// Writes several outputs as one: every regular file goes to a temporary file first, devices
// and pipes are written next, and only then are the temporary files renamed into place. If
// any write fails, no regular file is replaced. Throws OutputError.
void write_outputs(const std::vector<std::pair<std::string, std::string>>& outputs);
// Fails early (OutputError) when `path` cannot be written, before any work is done.
void check_writable(const std::string& path);

}  // namespace pgbench
