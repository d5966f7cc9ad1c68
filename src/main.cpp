// pgbench: the command line. Parsing and every error -> exit code mapping happen here.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "cli/common.hpp"
#include "cli/completion.hpp"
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
      << "print a bash completion script (pgbench completion bash)\n";
  out << "\n'pgbench help <command>' or 'pgbench <command> --help' shows a command's options, defaults and examples.\n";
}

// An unexpected argument of a subcommand: a mistyped flag gets the nearest of the command's own
// flags (CLI11 lists the leftovers only, in reverse order).
std::string extras_message(const CLI::App& app) {
  const auto subs = app.get_subcommands();
  if (subs.empty()) return "";
  const CLI::App* sub = subs.front();
  std::vector<std::string> flags;
  for (const CLI::App* a : {sub, &app})
    for (const CLI::Option* o : a->get_options())
      for (const auto& n : o->get_lnames()) flags.push_back("--" + n);
  const std::string name = sub->get_name();
  std::vector<std::string> rest = app.remaining(true);
  for (const auto& a : rest) {
    if (a.rfind("--", 0) != 0) continue;
    const std::string flag = a.substr(0, a.find('='));
    const std::string hint = pgbench::did_you_mean(flag, flags);
    return "pgbench " + name + ": unknown option " + flag + (hint.empty() ? "" : " (did you mean " + hint + "?)") +
           "; 'pgbench help " + name + "' lists its options";
  }
  if (!rest.empty())
    return "pgbench " + name + ": unexpected argument \"" + rest.front() + "\"; 'pgbench help " + name +
           "' lists its options";
  return "";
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
  app.footer("\nAlso: pgbench completion bash   print a bash completion script\n");
  // the global flags are also accepted after the subcommand (pgbench train -q ...)
  app.fallthrough();
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "only warnings and errors on stderr");
  app.add_flag("-v,--verbose", verbose, "debug messages on stderr too");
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
    if (auto* threads = sub.get_option_no_throw("--threads")) threads->check(CLI::Range(0, 1024));
    // one check for every real-valued flag: a finite number (nan, inf and 1e999 are refused)
    for (CLI::Option* opt : sub.get_options())
      if (opt->get_type_name().find("FLOAT") != std::string::npos) opt->check(cli::finite_number());
  }

  // `pgbench completion bash`: the completion script, generated from the definition above
  if (std::string(args[1]) == "completion") {
    if (args.size() == 3 && (std::string(args[2]) == "--help" || std::string(args[2]) == "-h")) {
      std::cout << "print a bash completion script\nUsage: pgbench completion bash\n\nExamples:\n"
                   "  source <(pgbench completion bash)\n"
                   "  pgbench completion bash > ~/.local/share/bash-completion/completions/pgbench\n";
      return kExitOk;
    }
    if (args.size() != 3 || std::string(args[2]) != "bash") {
      std::cerr << "usage: pgbench completion bash (the only shell it knows)\n";
      return kExitUsage;
    }
    std::cout << cli::bash_completion(app);
    return kExitOk;
  }

  // an unknown subcommand: name it and suggest the nearest (CLI11 only says one is required)
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string a = args[i];
    if (a.empty() || a[0] == '-') continue;
    std::vector<std::string> names;
    for (const auto& c : cli::commands()) names.emplace_back(c.name);
    if (std::find(names.begin(), names.end(), a) != names.end()) break;
    const std::string hint = did_you_mean(a, names);
    std::cerr << "unknown subcommand \"" << a << "\"" << (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)")
              << "\nRun 'pgbench help' for the list of subcommands.\n";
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
    const std::string m = extras_message(app);
    if (m.empty())
      app.exit(e);
    else
      std::cerr << m << "\n";
    return kExitUsage;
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
  } catch (const FolderBusy& e) {
    spdlog::error("{}", e.what());
    return kExitTempFail;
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
