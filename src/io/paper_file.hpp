#pragma once
// The one reader of the paper's numbers (docs/paper-numbers.json, compiled in; report --paper
// FILE): every key the report reads checked against the schema, errors naming the file and the
// JSON pointer (ConfigError, exit 65). The report then reads the checked document.
#include <string>

#include "core/json.hpp"

namespace pgbench {

// `text` parsed and checked; `source` names it in messages.
Json parse_paper_numbers(const std::string& text, const std::string& source);
Json read_paper_numbers(const std::string& path);

}  // namespace pgbench
