// pgbench: the command line. Parsing and every error -> exit code mapping happen here.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "cli/common.hpp"
#include "config/load.hpp"
#include "core/error.hpp"
#include "core/simd.hpp"
#include "pgbench/build_info.hpp"

int main(int argc, char** argv) {
  using namespace pgbench;
  // logs go to stderr; data goes to stdout or files
  auto logger = spdlog::stderr_color_mt("pgbench");
  logger->set_pattern("[%H:%M:%S] %^%l%$ %v");
  spdlog::set_default_logger(logger);
  cli::set_argv(argc, argv);

  CLI::App app{"pgbench: policy-gradient methods on the cart-pole benchmark (Riedmiller, Peters, Schaal 2007)"};
  app.set_version_flag(
      "--version", std::string(build::kVersion) + " (" + build::kGitCommit + "), SIMD code path " + simd_code_path());
  app.require_subcommand(1);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "only warnings and errors on stderr");
  app.parse_complete_callback([&quiet] {
    if (quiet) spdlog::set_level(spdlog::level::warn);
  });
  for (const auto& c : cli::commands()) {
    CLI::App& sub = *app.add_subcommand(c.name, c.description);
    c.setup(sub);
    // one bound for every command's thread count (0: all cores)
    if (auto* threads = sub.get_option_no_throw("--threads")) threads->check(CLI::Range(0, 1024));
  }

  // an unknown subcommand: name it and suggest the nearest (CLI11 only says one is required)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.empty() || a[0] == '-') continue;
    std::vector<std::string> names;
    for (const auto& c : cli::commands()) names.emplace_back(c.name);
    if (std::find(names.begin(), names.end(), a) != names.end()) break;
    const std::string hint = did_you_mean(a, names);
    std::cerr << "unknown subcommand \"" << a << "\"" << (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)")
              << "\nRun with --help for the list of subcommands.\n";
    return kExitUsage;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  } catch (const RegressionFound& e) {
    spdlog::warn("{}", e.what());
    return kExitFailure;
  } catch (const UsageError& e) {
    spdlog::error("{}", e.what());
    return kExitUsage;
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitDataErr;
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return kExitNoInput;
  } catch (const OutputError& e) {
    spdlog::error("{}", e.what());
    return kExitCantCreate;
  } catch (const Interrupted& e) {
    spdlog::warn("{}", e.what());
    return kExitInterrupted;
  } catch (const std::bad_alloc&) {
    spdlog::error("out of memory (a protocol or sweep too large for this machine?)");
    return kExitSoftware;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return kExitSoftware;
  }
  return kExitOk;
}
