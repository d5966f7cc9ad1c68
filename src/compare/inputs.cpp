// Reading the two sides of a comparison: a result file, a sweep's index.json or its folder,
// every file through its checked reader.
#include <filesystem>

#include "compare/compare.hpp"
#include "config/load.hpp"
#include "io/result_file.hpp"
#include "io/sweep_index.hpp"

namespace pgbench {
namespace fs = std::filesystem;

ResultSet load_results(const std::string& path) {
  ResultSet s;
  s.source = path;
  std::error_code ec;
  fs::path file(path);
  if (fs::is_directory(file, ec)) file /= "index.json";
  Json j = read_json_file(file.string());
  if (looks_like_index(j)) {
    s.sweep = true;
    const fs::path dir = file.parent_path();
    const SweepIndex ix = parse_sweep_index(std::move(j), file.string());
    for (const auto& e : ix.experiments) {
      ResultDoc d;
      d.name = e.name;
      d.source = (dir / e.file).string();
      ResultFile f = read_result_file(d.source);
      d.config = echo_json(f.config);
      d.levels = f.levels;
      d.schema_version = f.schema_version;
      d.doc = std::move(f.doc);
      s.experiments.push_back(std::move(d));
    }
    return s;
  }
  ResultFile f = parse_result(std::move(j), file.string());
  s.experiments.push_back({"run", file.string(), std::move(f.doc), echo_json(f.config), f.levels, f.schema_version});
  return s;
}

}  // namespace pgbench
