#pragma once
// What kind of pgbench file a JSON document is, so that a file given where another kind is
// expected (a result file as --preset, a preset as a sweep file) is refused with what it is and
// the command that reads it, instead of "/context: unknown key". Every JSON file pgbench writes
// opens with its envelope, "kind" and "schema_version" (io/envelope.hpp reads it); a file written
// before the envelope existed is known by its top-level keys.
#include <string>

#include "core/json.hpp"

namespace pgbench {

enum class FileKind {
  kUnknown,       // none of these: the reader of the expected kind names what is wrong
  kPreset,        // plant / policy / estimator / updater / init / protocol (the config's sections)
  kSweepFile,     // base / set / experiments / axes
  kTuneFile,      // configurations / methods
  kTunePicks,     // a tuning's picks.json ("format": "pgbench-tune/2" before the envelope)
  kResult,        // a train or sweep result: config / runs
  kOptimum,       // pgbench optimum's result: exact / budget
  kSweepIndex,    // a sweep folder's index.json: context / sweep / experiments
  kJobFile,       // one job of a sweep: run / sweep_hash
  kJobList,       // a sweep folder's jobs/sweep.json: jobs / sweep_hash
  kEvaluate,      // pgbench evaluate's JSON
  kEstimate,      // pgbench estimate's JSON
  kRollouts,      // pgbench estimate --dump's rollouts
  kSimulate,      // pgbench simulate's JSON
  kFileManifest,  // a folder's .pgbench-files.json: the files pgbench wrote there
  kCompare,       // pgbench compare --json's report
  kReportValues,  // pgbench report --values: the named values its sentences are computed from
};

// The envelope of a kind pgbench writes: its "kind" and the "schema_version" this build writes,
// raised whenever a key is added, removed or changes meaning. {nullptr, 0} for the kinds users
// write (presets, sweep and tune files) and kUnknown.
struct Schema {
  const char* kind = nullptr;
  int version = 0;
  int first = 0;  // the first version with the envelope: an envelope of an earlier one is refused
};
Schema schema_of(FileKind k);

// {"kind": ..., "schema_version": ...}: the first keys of every JSON file of kind k.
Json envelope(FileKind k);

FileKind file_kind(const Json& doc);

// "" when `doc` is of the kind `expected` or of no known kind; otherwise what it is and how to use it, e.g.
// "this is a result file, not a preset: 'pgbench evaluate --from r.json' tests its controller".
std::string wrong_kind_text(const Json& doc, FileKind expected, const std::string& path);

// Throws ConfigError "SOURCE: this is ..." when wrong_kind_text says so; `command_path` is the
// path its hint names ("": SOURCE itself; stdin's hint names FILE).
void require_kind(const Json& doc, FileKind expected, const std::string& source, const std::string& command_path = "");

}  // namespace pgbench
