// The bad-input corpus (tests/bad-inputs/cases.json): every case is run through the real
// binary in a fresh folder; it must exit with its documented code, print a one-line message
// containing the expected fragments, and leave the folder as it was.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
const std::string kMemoryLimit;
#else
const std::string kMemoryLimit = "ulimit -v 4000000 && ";
#endif
using nlohmann::json;

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) s.insert(fs::relative(e.path(), dir).string());
  return s;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) v.push_back(l);
  return v;
}

}  // namespace

TEST_CASE("bad_inputs: every case of the corpus is rejected cleanly", "[bad_inputs][cli]") {
  const json cases =
      json::parse(pgbench::testing::read_text(fs::path(PGBENCH_TESTS_DIR) / "bad-inputs" / "cases.json"));
  REQUIRE(cases.size() >= 60);
  static std::atomic<unsigned> counter{0};
  std::set<std::string> names;
  for (const auto& c : cases) {
    const std::string name = c.at("name");
    REQUIRE(names.insert(name).second);  // names are unique
    DYNAMIC_SECTION(name) {
      const fs::path root =
          fs::temp_directory_path() / ("pgbench_bad_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
      const fs::path work = root / "work";
      fs::create_directories(work);
      for (auto it = c.at("files").begin(); it != c.at("files").end(); ++it) {
        std::ofstream out(work / it.key(), std::ios::binary);
        out << it.value().get<std::string>();
      }
      const auto before = entries(work);
      // a case that is wrongly accepted would start real work: bound its time, and its memory
      // where no sanitizer needs a huge shadow mapping (ASan and TSan fail under ulimit -v)
      std::string cmd = "cd " + quote(work.string()) + " && " + kMemoryLimit + "timeout -k 2 20 " + quote(PGBENCH_EXE);
      for (const auto& a : c.at("args")) cmd += " " + quote(a.get<std::string>());
      cmd += " </dev/null >" + quote((root / "out").string()) + " 2>" + quote((root / "err").string());
      const int status = std::system(cmd.c_str());
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      const std::string err = pgbench::testing::read_text(root / "err");
      const std::string out = pgbench::testing::read_text(root / "out");
      INFO(cmd << "\nstderr:\n" << err << "stdout:\n" << out);
      CHECK(code == c.at("code").get<int>());
      for (const auto& m : c.at("message")) CHECK(err.find(m.get<std::string>()) != std::string::npos);
      // one line naming the problem: one logged error, or a usage error's "pgbench CMD: ..." line
      const auto ls = lines_of(err);
      const auto errors = std::count_if(ls.begin(), ls.end(),
                                        [](const std::string& l) { return l.find("] error ") != std::string::npos; });
      if (errors == 0) {
        CHECK(code == 2);
        REQUIRE(ls.size() == 1);
        CHECK(std::regex_search(ls[0], std::regex("^pgbench( [a-z]+)?: ")));
      } else {
        CHECK(errors == 1);
      }
      CHECK(out.empty());
      CHECK(entries(work) == before);
      std::error_code ec;
      fs::remove_all(root, ec);
    }
  }
}
