// The documentation that is generated from code stays in sync with it.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "cli/common.hpp"
#include "config/load.hpp"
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
