#pragma once
// The `context` block that opens every JSON result file: where and how it was made. It is the
// only part of a result that may differ between two runs of the same command.
#include <string>
#include <vector>

#include "io/output.hpp"

namespace pgbench {

// An external method's program as it ran: its command and, when the command names an existing
// file, that file and the FNV-1a 64 hash of its bytes, so that a result says which version of
// the script made it. The file: after an interpreter (python*, perl, ruby, node, Rscript, julia,
// bash, sh, octave, matlab), the first word that is not an option and names a file (the script
// of "python3 m.py --config c.json"); otherwise the first word, when it names one ("./m").
struct ExternalProgram {
  std::string command;
  std::string script;          // "" when the command names no existing file
  std::string script_fnv1a64;  // 16 hex digits
};
// The record of `command`, read from the current folder.
ExternalProgram external_program(const std::string& command);

struct RunContext {
  std::vector<std::string> argv;
  int threads = 1;
  std::string started_utc;  // ISO 8601
  double wall_time_s = 0.0;
  // > 0: the results were gathered from this many jobs that ran in more than one run (a resumed
  // sweep, merged shards), and wall_time_s is the sum of their wall times, not one run's
  int summed_jobs = 0;
  std::vector<ExternalProgram> external;  // the programs of external methods, once each ("external")
};

std::string utc_now_iso8601();
// The block, with the machine it ran on: its CPU model (/proc/cpuinfo; "" when unknown), its
// cores and the SIMD code path the plants' kernels run (core/simd.hpp).
Json context_json(const RunContext& c);

class JsonIn;
// The one check of a context block read back: known keys only, each of its type. `complete`:
// the keys every version has written must be there (an index, an optimum result); a result or
// job file of an earlier version may lack some. cpu, cores and simd_path are newer, optional.
void check_context(const JsonIn& at, bool complete = true);

}  // namespace pgbench
