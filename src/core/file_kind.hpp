#pragma once
// What kind of pgbench file a JSON document is, from its top-level keys alone, so that a file
// given where another kind is expected (a result file as --preset, a preset as a sweep file) is
// refused with what it is and the command that reads it, instead of "/context: unknown key".
#include <string>

#include "core/json.hpp"

namespace pgbench {

enum class FileKind {
  kUnknown,     // none of these: the reader of the expected kind names what is wrong
  kPreset,      // plant / policy / estimator / updater / init / protocol (the config's sections)
  kSweepFile,   // base / set / experiments / axes
  kTuneFile,    // configurations / methods
  kTunePicks,   // format "pgbench-tune/N"
  kResult,      // a train or sweep result: config / runs
  kOptimum,     // pgbench optimum's result: exact / budget
  kSweepIndex,  // a sweep folder's index.json: context / sweep / experiments
  kJobFile,     // one job of a sweep: run / sweep_hash
  kJobList,     // a sweep folder's jobs/sweep.json: jobs / sweep_hash
};

FileKind file_kind(const Json& doc);

// "" when `doc` is of the kind `expected` or of no known kind; otherwise what it is and how to use it, e.g.
// "this is a result file, not a preset: 'pgbench evaluate --from r.json' tests its controller".
std::string wrong_kind_text(const Json& doc, FileKind expected, const std::string& path);

// Throws ConfigError "SOURCE: this is ..." when wrong_kind_text says so; `command_path` is the
// path its hint names ("": SOURCE itself; stdin's hint names FILE).
void require_kind(const Json& doc, FileKind expected, const std::string& source, const std::string& command_path = "");

}  // namespace pgbench
