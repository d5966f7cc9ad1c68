#include "io/sweep_index.hpp"

#include <limits>
#include <set>

#include "config/load.hpp"
#include "core/error.hpp"
#include "core/input.hpp"
#include "io/context.hpp"
#include "io/envelope.hpp"
#include "io/jobfile.hpp"
#include "stats/level.hpp"

namespace pgbench {
namespace fs = std::filesystem;

const std::vector<std::string>& reserved_experiment_names() {
  static const std::vector<std::string> names{"index", "summary", "curves", "jobs", "figures", "report", "beyond"};
  return names;
}

std::string experiment_name_problem(const std::string& name) {
  if (name.empty()) return "an empty name";
  if (name.size() > 200) return "longer than 200 bytes";
  if (name.find_first_of(std::string("/\\\0", 3)) != std::string::npos) return "a name with '/', '\\' or NUL is a path";
  if (name.front() == '.') return "a name starting with '.' is hidden (and the folder's own files start so)";
  if (is_temporary_name(name)) return "the name of a temporary file";
  std::string lower;
  for (char ch : name) lower += static_cast<char>(ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch);
  for (const auto& r : reserved_experiment_names())
    if (lower == r) return "\"" + r + "\" is reserved for the sweep folder's own files";
  return "";
}

bool looks_like_index(const Json& doc) { return doc.is_object() && doc.contains("experiments"); }

SweepIndex parse_sweep_index(Json doc, const std::string& source) {
  SweepIndex ix;
  ix.source = source;
  ix.doc = std::move(doc);
  const JsonIn root(ix.doc, ix.source);
  if (file_kind(ix.doc) == FileKind::kResult) root.fail("a train result, not a sweep's index.json");
  if (file_kind(ix.doc) == FileKind::kOptimum) root.fail("a result of pgbench optimum, not a sweep's index.json");
  const int version = read_envelope(root, FileKind::kSweepIndex);
  root.object({"kind", "schema_version", "context", "sweep", "experiments"});
  check_context(root.at("context"));
  // the sweep file; null (or, before, "") for a sweep of --preset / --set
  if (const auto sw = root.at("sweep"); !sw.json().is_null()) ix.sweep = sw.string();
  const JsonIn list = root.at("experiments");
  const std::size_t n = list.array();
  if (n == 0) list.fail("a sweep has at least one experiment");
  std::set<std::string> names;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonIn e = list[i];
    e.object({"name", "description", "file", "method", "updater", "summary"});
    SweepIndexEntry x;
    x.name = e.at("name").string();
    if (const std::string why = experiment_name_problem(x.name); !why.empty()) e.at("name").fail(why);
    if (!names.insert(x.name).second) e.at("name").fail("experiment " + x.name + " is listed twice");
    if (const auto d = e.find("description")) x.description = d->string();
    x.file = e.at("file").string();
    // the experiment's own file in this folder: no path, and never a file the folder uses itself
    if (x.file != x.name + ".json")
      e.at("file").fail("expected \"" + x.name + ".json\" (each experiment's result file is named after it)");
    if (x.file == "index.json") e.at("file").fail("the index itself");
    x.method = e.at("method").string();
    // null for a direct-search method ("" before)
    if (const auto u = e.at("updater"); !u.json().is_null()) x.updater = u.string();
    const JsonIn s = e.at("summary");
    s.object({"initial", "best", "best_episode", "episodes_to", "final", "diverged"});
    s.at("initial").number_or_null();
    if (version >= 2) {
      s.at("final").number_or_null();
      s.at("diverged").int_in(0, std::numeric_limits<int>::max());
    } else {
      for (const char* key : {"final", "diverged"})
        if (const auto v = s.find(key)) v->fail("is not a key of a version 1 index");
    }
    s.at("best").number_or_null();
    s.at("best_episode").int_in(0, std::numeric_limits<int>::max());
    // the levels are the plant's: any names, each the episodes to it or null
    const JsonIn to = s.at("episodes_to");
    if (!to.json().is_object()) to.fail("expected an object of levels, got " + json_kind(to.json()));
    for (auto it = to.json().begin(); it != to.json().end(); ++it) {
      const JsonIn l = to.at(it.key());
      if (const std::string why = level_name_problem(it.key()); !why.empty()) l.fail(why);
      if (!l.json().is_null()) l.int_in(0, std::numeric_limits<int>::max());
    }
    ix.experiments.push_back(std::move(x));
  }
  return ix;
}

SweepIndex read_sweep_index(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw InputError("cannot read " + dir.string() + ": no such folder");
  if (!fs::is_directory(dir, ec))
    throw InputError("cannot read " + dir.string() + ": not a folder of sweep results (a sweep's output folder)");
  const std::string p = (dir / "index.json").string();
  return parse_sweep_index(parse_json_text(read_input_file(p), p), p);
}

}  // namespace pgbench
