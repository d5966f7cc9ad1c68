#pragma once
// Usage errors in one voice: what CLI11 refuses, and what a command refuses as a UsageError,
// becomes one line "pgbench CMD: WHAT" (exit 2), e.g.
//   pgbench train: --seeds: "many" is not an integer
//   pgbench train: unknown option --episode (did you mean --episodes?); 'pgbench help train' lists its options
// instead of CLI11's own texts ("Could not convert", "At Most 1 required", a bound printed
// with 300 digits, "Run with --help for more information.").
#include <CLI/CLI.hpp>
#include <string>

namespace pgbench::cli {

// The line for an error CLI11 raised while parsing `app` for `command` ("" when no subcommand
// was named).
std::string usage_error_line(const CLI::ParseError& e, const CLI::App& app, const std::string& command);

// The line for arguments CLI11 left over: an unknown flag with the nearest of the command's own
// ("did you mean"), or an unexpected argument ("" when there is none).
std::string extras_line(const CLI::App& app);

// The line for a command's own UsageError text: "pgbench CMD: " and the text without a leading
// "CMD: " of its own.
std::string usage_error_line(const std::string& what, const std::string& command);

// A check for a flag that must be > 0 (CLI11's PositiveNumber prints its bound with 300 digits).
CLI::Validator positive_number();

// A check for an unsigned flag (the seeds): digits only, so that "-1" is refused instead of
// wrapping around to 2^64 - 1.
CLI::Validator unsigned_integer();

// An integer flag in [lo, hi]: checked, with the range at the end of its help ("(0 .. 1024)")
// instead of CLI11's "INT:INT in [0 - 1024]" in place of its type. Returns `o`.
CLI::Option* in_range(CLI::Option* o, long long lo, long long hi);

}  // namespace pgbench::cli
