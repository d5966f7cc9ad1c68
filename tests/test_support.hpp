#pragma once
// Small helpers shared by the test files.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pgbench::testing {

// The whole content of a file ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace pgbench::testing
