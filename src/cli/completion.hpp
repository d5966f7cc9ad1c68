#pragma once
// `pgbench completion bash`: a bash completion script generated from the command-line
// definition itself (every subcommand, its flags, and the registry's names where a flag takes
// one), so that it cannot fall behind the CLI. CMake installs its output as
// share/bash-completion/completions/pgbench.
#include <CLI/CLI.hpp>
#include <string>

namespace pgbench::cli {

std::string bash_completion(const CLI::App& app);

}  // namespace pgbench::cli
