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
  }
  return "";
}

}  // namespace

FileKind file_kind(const Json& doc) {
  if (!doc.is_object()) return FileKind::kUnknown;
  const auto has = [&](const char* k) { return doc.contains(k); };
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
