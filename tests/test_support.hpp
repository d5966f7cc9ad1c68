#pragma once
// Small helpers shared by the test files.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pgbench::testing {

// The command line of an example external method (examples/methods/SCRIPT), run by Debian's
// python3, which has numpy (python3-numpy, a test dependency), whatever python3 PATH finds first.
inline std::string example_method(const std::string& script) {
  return "/usr/bin/python3 " + std::string(PGBENCH_EXAMPLES_DIR) + "/methods/" + script;
}

// The whole content of a file ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// An empty folder /tmp/<prefix>-<pid>, made anew.
inline std::filesystem::path fresh_temp_dir(const std::string& prefix) {
  const auto d = std::filesystem::temp_directory_path() / (prefix + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The exit code and stderr of a shell command (stdout discarded; stderr kept in DIR/stderr.log).
struct ShellRun {
  int code = -1;  // -1: it did not exit normally
  std::string err;
};
inline ShellRun run_shell(const std::string& cmd, const std::filesystem::path& dir) {
  const auto log = dir / "stderr.log";
  const int status = std::system((cmd + " >/dev/null 2>" + log.string()).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(log)};
}

}  // namespace pgbench::testing
