#pragma once
// The tool's error types, thrown only at the edges (config, I/O, registry) and mapped to exit
// codes in one place (main.cpp). The numerical core never throws.
#include <stdexcept>
#include <string>

namespace pgbench {

// Documented exit codes (docs/usage.md#exit-codes).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,  // internal error: a bug, please report
  kExitUsage = 2,    // bad command line (CLI11)
  kExitConfig = 3,   // invalid preset, --set override, flag value or component name
  kExitIo = 4,       // a file could not be read or written
};

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pgbench
