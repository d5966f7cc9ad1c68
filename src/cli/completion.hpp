#pragma once
// `pgbench completion bash|zsh|fish`: completion scripts generated from the command-line
// definition itself (every subcommand, its flags, and the registry's names where a flag takes
// one), so that they cannot fall behind the CLI. All three come from one model of it. CMake
// installs them where each shell looks: share/bash-completion/completions/pgbench,
// share/zsh/site-functions/_pgbench and share/fish/vendor_completions.d/pgbench.fish.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace pgbench::cli {

struct CompletionFlag {
  std::vector<std::string> names;  // -o --output
  bool takes_value = false;
  std::string values;  // the words a value is one of; "": a file name (or a number)
  std::string help;    // one line, without quotes or brackets
  bool repeatable = false;
};
struct CompletionCommand {
  std::string name, help;
  std::vector<CompletionFlag> flags;
};
struct CompletionModel {
  std::vector<CompletionCommand> commands;
  std::vector<CompletionFlag> global;  // -q -v -V -h: accepted before and after the command
};

CompletionModel completion_model(const CLI::App& app);
std::string bash_completion(const CompletionModel& m);
std::string zsh_completion(const CompletionModel& m);
std::string fish_completion(const CompletionModel& m);

// the shells completion_script knows, and the script for one ("" for another)
std::vector<std::string> completion_shells();
std::string completion_script(const CLI::App& app, const std::string& shell);

}  // namespace pgbench::cli
