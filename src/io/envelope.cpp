#include "io/envelope.hpp"

#include <limits>
#include <string>

namespace pgbench {

int read_envelope(const JsonIn& root, FileKind k, std::initializer_list<std::pair<const char*, int>> legacy) {
  const Schema s = schema_of(k);
  const auto kind = root.find("kind");
  const auto format = root.find("format");
  if (kind) {
    if (format) format->fail("a file has either an envelope (kind, schema_version) or a format, not both");
    if (const std::string name = kind->string(); name != s.kind)
      kind->fail("\"" + name + "\" is not \"" + s.kind + "\" (the file is of another kind)");
    const JsonIn v = root.at("schema_version");
    const auto version = static_cast<int>(v.integer(1, std::numeric_limits<int>::max()));
    if (version < s.first)
      v.fail(std::to_string(version) + " had no envelope (kind and schema_version began with version " +
             std::to_string(s.first) + ")");
    if (version > s.version)
      v.fail(std::to_string(version) + " is newer than this build reads (" + std::to_string(s.version) +
             "): a file of a later pgbench");
    return version;
  }
  if (const auto v = root.find("schema_version")) v->fail("is given without a kind");
  if (!format) return 0;
  const std::string f = format->string();
  std::string known;
  for (const auto& [name, version] : legacy) {
    if (f == name) return version;
    known += std::string(known.empty() ? "" : ", ") + name;
  }
  format->fail("\"" + f + "\" is not a format this build reads (" +
               (known.empty() ? std::string("it writes ") + s.kind + " files with an envelope" : known) + ")");
}

}  // namespace pgbench
