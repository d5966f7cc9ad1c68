// report/findings.hpp: a findings file quotes the page's values by name, and states no result
// by hand; the shipped findings files (docs/beyond-notes.md, docs/plants/*-notes.md) hold none.
#include <catch2/catch.hpp>
#include <filesystem>
#include <regex>

#include "core/error.hpp"
#include "report/findings.hpp"
#include "test_support.hpp"

using namespace pgbench::report;
using pgbench::testing::read_text;
namespace fs = std::filesystem;

TEST_CASE("findings: {{names}} are filled from the page's values, an unknown one is refused", "[findings]") {
  const NamedValues v{{"vpg-rprop.noisy.iqm_final", "-631.8"}, {"best.noisy.iqm_final", "fd-rprop"}};
  CHECK(fill_findings("{{best.noisy.iqm_final}} leads; VPG-Rprop {{vpg-rprop.noisy.iqm_final}}.", v, "n.md") ==
        "fd-rprop leads; VPG-Rprop -631.8.");
  CHECK(fill_findings("no names here", v, "n.md") == "no names here");
  CHECK(fill_findings("a code span shows `{{name}}` as it is", v, "n.md") == "a code span shows `{{name}}` as it is");
  CHECK_THAT(
      [&] {
        try {
          fill_findings("{{vpg-rprop.noisy.iqm_fnal}}", v, "n.md");
        } catch (const pgbench::ConfigError& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      Catch::Contains("n.md") && Catch::Contains("iqm_fnal") && Catch::Contains("vpg-rprop.noisy.iqm_final"));
  CHECK_THROWS_AS(fill_findings("{{open", v, "n.md"), pgbench::ConfigError);
}

TEST_CASE("findings: a number stated by hand is found, unless a command measures it or it is a level", "[findings]") {
  CHECK(bare_numbers("- VPG ends at {{vpg.final}}, 20 repeats of 50,000 episodes.").empty());
  CHECK(bare_numbers("- VPG ends at −51.3 after 2,550 episodes.") == std::vector<std::string>{"−51.3"});
  CHECK(bare_numbers("- P = 0.82, a gap of 12%.") == std::vector<std::string>{"0.82", "12%"});
  CHECK(bare_numbers("- x86-64, V1-t and top-10 are words; `noise 0.05` is code.").empty());
  CHECK(bare_numbers("- `pgbench train --seeds 20` gives −840 to −906.").empty());
  CHECK(bare_numbers("- past −120 and -80", {"-120", "-80"}).empty());
  CHECK(bare_numbers("- one\n\n- two at 0.5") == std::vector<std::string>{"0.5"});
}

TEST_CASE("findings: the shipped findings files state no result by hand", "[findings][docs]") {
  const fs::path docs = fs::path(PGBENCH_SOURCE_DIR) / "docs";
  std::vector<std::pair<fs::path, fs::path>> pairs{{docs / "beyond-notes.md", docs / "beyond.md"}};
  for (const auto& e : fs::directory_iterator(docs / "plants")) {
    const std::string name = e.path().filename().string();
    if (name.size() > 9 && name.ends_with("-notes.md"))
      pairs.emplace_back(e.path(), docs / "plants" / (name.substr(0, name.size() - 9) + ".md"));
  }
  REQUIRE(pairs.size() == 4);
  for (const auto& [notes, page] : pairs) {
    // the page's level columns, "| > -120 |": the levels a finding may name
    std::vector<std::string> levels;
    const std::string text = read_text(page);
    static const std::regex level(R"(\| > (-?[0-9.]+) )");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), level); it != std::sregex_iterator(); ++it)
      levels.push_back((*it)[1].str());
    INFO(notes.string());
    CHECK(bare_numbers(read_text(notes), levels) == std::vector<std::string>{});
  }
}
