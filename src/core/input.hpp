#pragma once
// Reading input files (presets, sweep files, starts CSV, result files, notes): one place that
// tells a missing file from a folder, an unreadable file or an absurdly large one.
#include <cstddef>
#include <string>

namespace pgbench {

// Inputs larger than this are refused rather than read into memory (a preset or result file of
// a sane sweep is a few MB).
inline constexpr std::size_t kMaxInputBytes = std::size_t{256} << 20;

// The whole content of `path`. Throws InputError naming the path and the reason: no such file,
// a directory, not readable, or larger than kMaxInputBytes.
std::string read_input_file(const std::string& path);

}  // namespace pgbench
