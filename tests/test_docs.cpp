// The documentation that is generated from code stays in sync with it.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/common.hpp"
#include "config/load.hpp"
#include "core/error.hpp"
#include "registry/registry.hpp"
#include "test_support.hpp"

using pgbench::testing::read_text;

TEST_CASE("docs: presets.md holds the current output of pgbench config --reference", "[docs]") {
  const std::string doc = read_text(std::string(PGBENCH_SOURCE_DIR) + "/docs/presets.md");
  REQUIRE_FALSE(doc.empty());
  // regenerate: see the comment at the top of docs/presets.md
  CHECK(doc.find(pgbench::config_reference_markdown()) != std::string::npos);
}

TEST_CASE("docs: the README mentions every registered component and subcommand", "[docs]") {
  const std::string readme = read_text(std::string(PGBENCH_SOURCE_DIR) + "/README.md");
  for (const auto& e : pgbench::method_table())
    CHECK(readme.find(std::string("`") + e.name + "`") != std::string::npos);
  for (const auto& e : pgbench::updater_table())
    CHECK(readme.find(std::string("`") + e.name + "`") != std::string::npos);
  for (const auto& c : pgbench::cli::commands()) {
    INFO(c.name);
    CHECK(readme.find(std::string("pgbench ") + c.name) != std::string::npos);
  }
}

TEST_CASE("docs: the exit codes are one table, in docs/cli.md, that matches the code's own list", "[docs]") {
  const std::string doc = read_text(std::string(PGBENCH_SOURCE_DIR) + "/docs/cli.md");
  const auto start = doc.find("## Exit codes\n");
  REQUIRE(start != std::string::npos);
  // the rows "| code | name | when |" of the table under the heading
  std::vector<std::pair<int, std::string>> rows;
  std::istringstream in(doc.substr(start));
  std::string line;
  std::getline(in, line);
  bool table = false;
  while (std::getline(in, line)) {
    if (line.rfind('|', 0) != 0) {
      if (table) break;
      continue;
    }
    table = true;
    if (line.rfind("|-", 0) == 0) continue;  // the header's rule
    const auto a = line.find(" | ", 2), b = line.find(" | ", a + 3);
    const std::string code = line.substr(2, a - 2);
    if (code == "code" || code.find_first_not_of("0123456789") != std::string::npos) continue;
    rows.emplace_back(std::stoi(code), line.substr(a + 3, b - a - 3));
  }
  std::vector<std::pair<int, std::string>> codes;
  for (const auto& c : pgbench::kExitCodeNames) codes.emplace_back(c.code, c.name);
  CHECK(rows == codes);
  // the README links to it instead of keeping a table of its own
  const std::string readme = read_text(std::string(PGBENCH_SOURCE_DIR) + "/README.md");
  CHECK(readme.find("docs/cli.md#exit-codes") != std::string::npos);
  CHECK(readme.find("| 65 |") == std::string::npos);
}
