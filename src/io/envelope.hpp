#pragma once
// Reading the envelope every JSON file pgbench writes opens with: "kind" and "schema_version"
// (core/file_kind.hpp lists them). A reader learns the version of the layout it reads, so it can
// read a file of an earlier pgbench and refuse one of a later one by name.
#include <initializer_list>
#include <utility>

#include "core/file_kind.hpp"
#include "io/checked_json.hpp"

namespace pgbench {

// The schema version of `root`, read as a file of kind k: its schema_version when it has an
// envelope; the version a `legacy` "format" string stands for in a file written before the
// envelope existed; 0 for a file with neither. Fails, naming the field, on a file of another kind,
// a version newer than this build writes, an unknown "format", or an envelope beside a "format".
int read_envelope(const JsonIn& root, FileKind k, std::initializer_list<std::pair<const char*, int>> legacy = {});

}  // namespace pgbench
