#pragma once
// The tool's error types, thrown only at the edges (config, I/O, registry) and mapped to exit
// codes in one place (main.cpp). The numerical core never throws.
#include <stdexcept>
#include <string>

namespace pgbench {

// Documented exit codes (docs/cli.md#exit-codes); 65, 66, 69, 70, 73 and 75 follow BSD sysexits.h.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,       // the command ran and found a failure (compare: a regression)
  kExitUsage = 2,         // bad command line (unknown flag or subcommand, missing or malformed value)
  kExitDataErr = 65,      // invalid input data: preset, sweep file, --set, flag value, names, CSV
  kExitNoInput = 66,      // an input file does not exist or cannot be read
  kExitUnavailable = 69,  // an external method's program could not be started, died or did not answer in time
  kExitSoftware = 70,     // internal error: a bug, please report it
  kExitCantCreate = 73,   // an output file or folder cannot be created or written (incl. a full disk)
  kExitTempFail = 75,     // another pgbench is writing the same folder (its lock is held); try later
  kExitInterrupted = 130  // stopped by SIGINT or SIGTERM; finished work is kept
};

// Every exit code with the name docs/cli.md#exit-codes gives it (a test checks that table).
struct ExitCodeName {
  int code;
  const char* name;
};
inline constexpr ExitCodeName kExitCodeNames[] = {
    {kExitOk, "ok"},
    {kExitFailure, "failure"},
    {kExitUsage, "usage"},
    {kExitDataErr, "invalid data"},
    {kExitNoInput, "no input"},
    {kExitUnavailable, "unavailable"},
    {kExitSoftware, "internal"},
    {kExitCantCreate, "cannot create"},
    {kExitTempFail, "folder busy"},
    {kExitInterrupted, "interrupted"},
};

// Invalid content: exit code 65.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A missing or unreadable input file: exit code 66.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output that cannot be created or written: exit code 73.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Another process holds the output folder's lock: exit code 75 (EX_TEMPFAIL).
class FolderBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A command-line error found after parsing (e.g. flags that exclude each other): exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The command ran and found what it checks for (compare: a regression): exit code 1.
class RegressionFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Repeats whose external method failed (the other repeats finished): exit code 65 when the
// first failed one broke the protocol, 69 when its program could not be reached; what() has one
// line per failed repeat.
class MethodFailed : public std::runtime_error {
 public:
  MethodFailed(const std::string& what, int code) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

// The run was stopped by a signal: exit code 130.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
  using std::runtime_error::runtime_error;
};

}  // namespace pgbench
