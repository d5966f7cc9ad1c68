// pgbench: the command line. Parsing and every error -> exit code mapping happen here.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "cli/common.hpp"
#include "cli/completion.hpp"
#include "cli/usage_error.hpp"
#include "config/load.hpp"
#include "core/error.hpp"
#include "core/simd.hpp"
#include "core/text.hpp"
#include "pgbench/build_info.hpp"

namespace {

// `pgbench` alone or `pgbench help`: the subcommands, one line each, as git lists its commands
void print_commands(std::ostream& out) {
  out << "usage: pgbench [-q | -v] <command> [options]\n\ncommands:\n";
  std::size_t width = 0;
  for (const auto& c : pgbench::cli::commands()) width = std::max(width, std::string(c.name).size());
  for (const auto& c : pgbench::cli::commands())
    out << "  " << c.name << std::string(width + 3 - std::string(c.name).size(), ' ') << c.description << "\n";
  out << "  completion" << std::string(width + 3 > 10 ? width + 3 - 10 : 1, ' ')
      << "print a completion script (pgbench completion bash, zsh or fish)\n";
  out << "\n'pgbench help <command>' or 'pgbench <command> --help' shows a command's options, defaults and examples.\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pgbench;
  // logs go to stderr, coloured on a terminal unless NO_COLOR is set (no-color.org); data goes to
  // stdout or files
  auto logger = spdlog::stderr_color_mt("pgbench");
  if (const char* nc = std::getenv("NO_COLOR"); nc && *nc)
    for (auto& sink : logger->sinks())
      if (auto* c = dynamic_cast<spdlog::sinks::stderr_color_sink_mt*>(sink.get()))
        c->set_color_mode(spdlog::color_mode::never);
  logger->set_pattern("[%H:%M:%S] %^%l%$ %v");
  spdlog::set_default_logger(logger);
  cli::set_argv(argc, argv);

  // `pgbench` alone lists the commands (a usage error, as git's); `pgbench help [CMD]`
  if (argc == 1) {
    print_commands(std::cout);
    return kExitUsage;
  }
  std::vector<char*> args(argv, argv + argc);
  char help_flag[] = "--help";
  if (std::string(argv[1]) == "help") {
    if (argc == 2) {
      print_commands(std::cout);
      return kExitOk;
    }
    args = {argv[0], argv[2], help_flag};
  }

  CLI::App app{"pgbench: policy-gradient methods on the cart-pole benchmark (Riedmiller, Peters, Schaal 2007)"};
  app.set_version_flag("-V,--version", "pgbench (policy search benchmark; not PostgreSQL's pgbench) " +
                                           std::string(build::kVersion) + " (" + build::kGitCommit +
                                           "), SIMD code path " + simd_code_path());
  app.require_subcommand(1);
  // completion is answered before CLI11 parses (below), so --help would not list it otherwise
  app.footer("\nAlso: pgbench completion bash|zsh|fish   print a completion script for that shell\n");
  // the global flags are also accepted after the subcommand (pgbench train -q ...)
  app.fallthrough();
  bool quiet = false, verbose = false;
  CLI::Option* quiet_flag = app.add_flag("-q,--quiet", quiet, "only warnings and errors on stderr, no progress line");
  app.add_flag("-v,--verbose", verbose, "debug messages on stderr too")->excludes(quiet_flag);
  app.parse_complete_callback([&quiet, &verbose] {
    if (quiet) spdlog::set_level(spdlog::level::warn);
    if (verbose) spdlog::set_level(spdlog::level::debug);
  });
  app.option_defaults()->always_capture_default();  // --help shows every option's default
  for (const auto& c : cli::commands()) {
    CLI::App& sub = *app.add_subcommand(c.name, c.description);
    c.setup(sub);
    std::string footer = "\nExamples:\n";
    for (std::string_view ex = c.examples; !ex.empty();) {
      const auto nl = ex.find('\n');
      footer += "  " + std::string(ex.substr(0, nl)) + "\n";
      ex = nl == std::string_view::npos ? std::string_view() : ex.substr(nl + 1);
    }
    sub.footer(footer);
    // one bound for every command's thread count (0: all cores)
    if (auto* threads = sub.get_option_no_throw("--threads")) cli::in_range(threads, 0, 1024);
    // one check for every real-valued flag: a finite number (nan, inf and 1e999 are refused)
    for (CLI::Option* opt : sub.get_options())
      if (opt->get_type_name().find("FLOAT") != std::string::npos) opt->check(cli::finite_number());
    // and for every unsigned one (the seeds) a whole number: "-1" would wrap to 2^64 - 1
    for (CLI::Option* opt : sub.get_options())
      if (opt->get_type_name().rfind("UINT", 0) == 0) opt->check(cli::unsigned_integer());
  }

  // `pgbench completion SHELL`: the completion script, generated from the definition above
  if (std::string(args[1]) == "completion") {
    if (args.size() == 3 && (std::string(args[2]) == "--help" || std::string(args[2]) == "-h")) {
      std::cout << "print a completion script for bash, zsh or fish\nUsage: pgbench completion bash|zsh|fish\n\n"
                   "Examples:\n"
                   "  source <(pgbench completion bash)\n"
                   "  pgbench completion bash > ~/.local/share/bash-completion/completions/pgbench\n"
                   "  pgbench completion zsh > ~/.zfunc/_pgbench     # with fpath+=(~/.zfunc) before compinit\n"
                   "  pgbench completion fish > ~/.config/fish/completions/pgbench.fish\n";
      return kExitOk;
    }
    const std::string script = args.size() == 3 ? cli::completion_script(app, args[2]) : "";
    if (script.empty()) {
      std::cerr << "pgbench completion: give one shell: bash, zsh or fish\n";
      return kExitUsage;
    }
    std::cout << script;
    return kExitOk;
  }

  // the command, and an unknown one named with the nearest (CLI11 only says one is required)
  std::string command;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string a = args[i];
    if (a.empty() || a[0] == '-') continue;
    std::vector<std::string> names;
    for (const auto& c : cli::commands()) names.emplace_back(c.name);
    if (std::find(names.begin(), names.end(), a) != names.end()) {
      command = a;
      break;
    }
    const std::string hint = did_you_mean(a, names);
    std::cerr << "pgbench: unknown command \"" << a << "\"" << (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)")
              << "; 'pgbench help' lists the commands\n";
    return kExitUsage;
  }

  try {
    app.parse(static_cast<int>(args.size()), args.data());
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError& e) {
    const std::string m = cli::extras_line(app);
    std::cerr << (m.empty() ? cli::usage_error_line(e, app, command) : m) << "\n";
    return kExitUsage;
  } catch (const CLI::ParseError& e) {
    std::cerr << cli::usage_error_line(e, app, command) << "\n";
    return kExitUsage;
  } catch (const RegressionFound& e) {
    spdlog::warn("{}", e.what());
    return kExitFailure;
  } catch (const UsageError& e) {
    std::cerr << cli::usage_error_line(e.what(), command) << "\n";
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
  } catch (const FolderBusy& e) {
    spdlog::error("{}", e.what());
    return kExitTempFail;
  } catch (const MethodFailed& e) {
    std::string line;
    for (std::istringstream lines(e.what()); std::getline(lines, line);) spdlog::error("{}", line);
    return e.code();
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
