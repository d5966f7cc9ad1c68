#include "core/file_kind.hpp"

#include "core/error.hpp"

namespace pgbench {
namespace {

const char* kind_name(FileKind k) {
  switch (k) {
    case FileKind::kUnknown:
      return "a file";
    case FileKind::kPreset:
      return "a preset";
    case FileKind::kSweepFile:
      return "a sweep file";
    case FileKind::kTuneFile:
      return "a tune file";
    case FileKind::kTunePicks:
      return "a tuning's picks.json";
    case FileKind::kResult:
      return "a result file";
    case FileKind::kOptimum:
      return "a result of pgbench optimum";
    case FileKind::kSweepIndex:
      return "a sweep folder's index.json";
    case FileKind::kJobFile:
      return "a job file of a sweep";
    case FileKind::kJobList:
      return "a sweep folder's job list";
    case FileKind::kEvaluate:
      return "a result of pgbench evaluate";
    case FileKind::kEstimate:
      return "a result of pgbench estimate";
    case FileKind::kRollouts:
      return "the rollouts of pgbench estimate --dump";
    case FileKind::kSimulate:
      return "a result of pgbench simulate";
    case FileKind::kFileManifest:
      return "a folder's list of the files pgbench wrote";
    case FileKind::kCompare:
      return "a report of pgbench compare";
    case FileKind::kReportValues:
      return "the values of pgbench report";
  }
  return "a file";
}

// How a file of kind `k` is used.
std::string use_of(FileKind k, const std::string& path) {
  switch (k) {
    case FileKind::kUnknown:
      return "";
    case FileKind::kPreset:
      return "'pgbench sweep --preset " + path + "' sweeps it with --set axes";
    case FileKind::kSweepFile:
      return "'pgbench sweep " + path + "' runs it";
    case FileKind::kTuneFile:
      return "'pgbench tune " + path + "' runs it";
    case FileKind::kTunePicks:
      return "scripts/apply-picks.py writes its picks into a sweep file";
    case FileKind::kResult:
      return "'pgbench evaluate --from " + path + "' tests its controller, and its \"config\" is the preset it ran";
    case FileKind::kOptimum:
      return "'pgbench report --optimum' reads it";
    case FileKind::kSweepIndex:
      return "'pgbench report' reads its folder";
    case FileKind::kJobFile:
    case FileKind::kJobList:
      return "'pgbench merge' reads its folder";
    case FileKind::kEvaluate:
    case FileKind::kEstimate:
    case FileKind::kRollouts:
    case FileKind::kSimulate:
      return "its \"config\" is the preset it ran";
    case FileKind::kFileManifest:
      return "pgbench keeps it to know which files of the folder are its own";
    case FileKind::kCompare:
    case FileKind::kReportValues:
      return "it is read by your scripts, not by pgbench";
  }
  return "";
}

constexpr FileKind kWritten[] = {
    FileKind::kTunePicks,    FileKind::kResult,   FileKind::kOptimum,     FileKind::kSweepIndex, FileKind::kJobFile,
    FileKind::kJobList,      FileKind::kEvaluate, FileKind::kEstimate,    FileKind::kRollouts,   FileKind::kSimulate,
    FileKind::kFileManifest, FileKind::kCompare,  FileKind::kReportValues};

}  // namespace

Schema schema_of(FileKind k) {
  // the version history of each is in docs/cli.md#file-formats
  switch (k) {
    case FileKind::kTunePicks:
      return {"tune-picks", 3, 3};  // 2: "format": "pgbench-tune/2"
    case FileKind::kResult:
      return {"train", 3, 3};  // 1, 2: "format": "pgbench-result/N"; 3: summary.final and .diverged
    case FileKind::kOptimum:
      return {"optimum", 2, 2};  // 1 (no envelope): repeats[] with their restarts as runs[]
    case FileKind::kSweepIndex:
      return {"sweep-index", 2, 2};  // 1 (no envelope): summary without final and diverged
    case FileKind::kJobFile:
      return {"job", 2, 2};  // 1: "format": "pgbench-job/1"
    case FileKind::kJobList:
      return {"job-list", 2, 2};  // 1: "format": "pgbench-sweep/1"
    case FileKind::kEvaluate:
      return {"evaluate", 1, 1};
    case FileKind::kEstimate:
      return {"estimate", 1, 1};
    case FileKind::kRollouts:
      return {"estimate-rollouts", 1, 1};
    case FileKind::kSimulate:
      return {"simulate", 1, 1};
    case FileKind::kFileManifest:
      return {"file-manifest", 2, 2};  // 1: "format": "pgbench-files/1"
    case FileKind::kCompare:
      return {"compare", 1, 1};
    case FileKind::kReportValues:
      return {"report-values", 1, 1};
    case FileKind::kUnknown:
    case FileKind::kPreset:
    case FileKind::kSweepFile:
    case FileKind::kTuneFile:
      break;
  }
  return {};
}

Json envelope(FileKind k) {
  const Schema s = schema_of(k);
  Json j = Json::object();
  j["kind"] = s.kind;
  j["schema_version"] = s.version;
  return j;
}

FileKind file_kind(const Json& doc) {
  if (!doc.is_object()) return FileKind::kUnknown;
  const auto has = [&](const char* k) { return doc.contains(k); };
  if (has("kind") && doc.at("kind").is_string()) {
    const auto name = doc.at("kind").get<std::string>();
    for (const FileKind k : kWritten)
      if (name == schema_of(k).kind) return k;
  }
  if (has("format") && doc.at("format").is_string() &&
      doc.at("format").get<std::string>().rfind("pgbench-tune", 0) == 0)
    return FileKind::kTunePicks;
  if (has("run") && has("sweep_hash")) return FileKind::kJobFile;
  if (has("jobs") && has("sweep_hash")) return FileKind::kJobList;
  if (has("context") && has("sweep") && has("experiments")) return FileKind::kSweepIndex;
  if (has("config") && has("runs")) return FileKind::kResult;
  if (has("exact") && has("budget")) return FileKind::kOptimum;
  if (has("configurations") && has("methods")) return FileKind::kTuneFile;
  if (has("experiments") || has("axes") || has("base") || has("set")) return FileKind::kSweepFile;
  // the config's sections, as echo_json writes them (a test keeps this list whole)
  for (const char* section : {"plant", "policy", "estimator", "updater", "init", "protocol"})
    if (has(section)) return FileKind::kPreset;
  return FileKind::kUnknown;
}

std::string wrong_kind_text(const Json& doc, FileKind expected, const std::string& path) {
  const FileKind k = file_kind(doc);
  if (k == expected || k == FileKind::kUnknown) return "";
  return std::string("this is ") + kind_name(k) + ", not " + kind_name(expected) + ": " + use_of(k, path);
}

void require_kind(const Json& doc, FileKind expected, const std::string& source, const std::string& command_path) {
  const std::string wrong = wrong_kind_text(doc, expected, command_path.empty() ? source : command_path);
  if (!wrong.empty()) throw ConfigError(source + ": " + wrong);
}

}  // namespace pgbench
