#pragma once
// Job files: one finished (experiment, repeat) of a sweep, stored on its own so that a sweep can
// be resumed, sharded over machines and merged. A job file carries the hash of the job's
// resolved config (and repeat index and format version); a file whose hash does not match, or
// that cannot be read back exactly, is not a finished job. Doubles are stored in shortest
// round-trip form (non-finite ones as "nan", "inf", "-inf"), so a run read back from its file is
// bit-identical to the one that was written.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "experiment/learn.hpp"
#include "io/context.hpp"
#include "io/output.hpp"
#include "registry/run_config.hpp"

namespace pgbench {

// Version 1 of job files had "format": "pgbench-job/1" where version 2 has the envelope (kind
// "job"); the run they hold is the same. The string stays the salt of every job's config hash, so
// that a sweep of an earlier version resumes with its job files.
inline constexpr const char* kJobFormatV1 = "pgbench-job/1";

// FNV-1a, 64 bits, and its 16 lower-case hex digits. `h` continues a hash over text that came
// before (a file read in pieces): fnv1a64(b, fnv1a64(a)) == fnv1a64(a + b).
inline constexpr std::uint64_t kFnv1a64Offset = 0xcbf29ce484222325ULL;
std::uint64_t fnv1a64(std::string_view text, std::uint64_t h = kFnv1a64Offset);
std::string hex64(std::uint64_t h);

// The hash of one job: the format version, the canonical dump of the resolved config and the
// repeat index.
std::string job_config_hash(const Config& cfg, int repeat);

struct JobRecord {
  std::string id;          // "<experiment>/<repeat>"
  std::string experiment;  // its name
  int repeat = 0;
  std::string config_hash;  // job_config_hash of the config it ran
  std::string sweep_hash;   // the sweep it was run for (information only)
  double wall_time_s = 0.0;
  std::string git_commit;  // of the pgbench that ran it (context; not part of the hash)
  RunResult run;
};

// The text of a job file (JSON, with a `context` block for the job alone).
std::string job_file_text(const JobRecord& job, const RunContext& ctx);
// Reads a job file back; nullopt with the reason in `why` when it is missing, unreadable,
// not JSON, of another format or incomplete.
std::optional<JobRecord> read_job_file(const std::filesystem::path& path, std::string& why);
// The same for a job file's text (`source` names it in `why`).
std::optional<JobRecord> parse_job_text(const std::string& text, const std::string& source, std::string& why);

// The same, and the run checked against the config it ran (io/result_file.hpp's check_run:
// parameter sizes, offset, evaluation points, seed, status): a job file whose hash matches but
// whose run was edited is not a finished job.
std::optional<JobRecord> read_job_for(const std::filesystem::path& path, const Config& cfg, std::string& why);

// The run of a job as exact JSON and back (throws ConfigError naming the pointer).
Json run_to_json(const RunResult& r);
class JsonIn;
RunResult run_from_json(const JsonIn& j);

// True for the name of a temporary file of write_output ("<name>.tmp.<pid>.<n>").
bool is_temporary_name(const std::string& filename);
// Removes temporary files (`*.tmp.<pid>.<n>`) below `dir` (two levels) last modified more than
// `age` ago: what a killed run left. Younger ones may belong to a live writer and are left.
// Returns how many were removed.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir, std::chrono::seconds age);

}  // namespace pgbench
