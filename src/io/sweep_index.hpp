#pragma once
// The one reader of a sweep's index.json and of the result files it lists (compare, report):
// the index checked against its schema, every entry's file the experiment's own result file in
// the same folder (<name>.json, a plain name: never the index itself, never outside the
// folder), each result read by read_result_file. Errors name the file and the JSON pointer.
#include <filesystem>
#include <string>
#include <vector>

#include "io/result_file.hpp"

namespace pgbench {

struct SweepIndexEntry {
  std::string name, description, file, method, updater;
};

struct SweepIndex {
  std::string source;  // DIR/index.json
  Json doc;            // checked: its context block is read by the reports
  std::string sweep;   // the sweep file it was run from ("" for --set axes alone)
  std::vector<SweepIndexEntry> experiments;
};

// DIR/index.json (InputError when DIR is not a folder or the file cannot be read).
SweepIndex read_sweep_index(const std::filesystem::path& dir);
SweepIndex parse_sweep_index(Json doc, const std::string& source);

// The names a sweep's output folder uses for its own files and folders (index.json, summary.*,
// curves.csv.gz, jobs/, figures/, report.md, beyond.md, the manifest and the lock): an experiment
// cannot be named one of them, in any case, since its result file is <name>.json.
const std::vector<std::string>& reserved_experiment_names();
// Why `name` cannot name an experiment (a path, a reserved name, too long), or "" when it can.
std::string experiment_name_problem(const std::string& name);

// Whether a parsed document looks like a sweep index (has "experiments"), for the commands that
// take either a result file or a folder.
bool looks_like_index(const Json& doc);

}  // namespace pgbench
