#include "cli/common.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "config/load.hpp"
#include "core/config_key.hpp"
#include "core/error.hpp"
#include "core/file_kind.hpp"
#include "core/input.hpp"
#include "core/simd.hpp"
#include "core/text.hpp"
#include "io/result_file.hpp"
#include "methods/external.hpp"
#include "pgbench/build_info.hpp"
#include "sweep/sweep.hpp"

namespace pgbench::cli {
namespace {
std::vector<std::string> g_argv;

constexpr std::array kCommands{
    Command{"train", "learn a controller with an estimator/updater pair over parallel repeats", setup_train,
            "pgbench train --method vpg --update rprop --seeds 4 --episodes 2000 -o vpg.json\n"
            "pgbench train --preset presets/paper/table3-enac-gd-0.01.json --csv curves.csv\n"
            "pgbench train --preset presets/lqr/dean.json --method ars-v1 --set estimator.ars.step_size=0.0003"},
    Command{"evaluate", "test a fixed controller on the paper's test protocol", setup_evaluate,
            "pgbench evaluate --gains 30.6,7.77,0.45,1.72\n"
            "pgbench evaluate --gains 66.38,17.2,10.0,11.11 --episodes 4000 --steps 5000\n"
            "pgbench evaluate --set plant.name=doublepole --gains=-0.68,-1.72,-45.0,-11.9,38.2,3.21"},
    Command{"simulate", "run one episode of a fixed controller and print its trajectory", setup_simulate,
            "pgbench simulate --gains 30.6,7.77,0.45,1.72 --state 0.1,0,0,0 -o trajectory.csv"},
    Command{"optimum",
            "the best linear controller for the test: exact for the LQR, a CMA-ES search of the test cost otherwise",
            setup_optimum,
            "pgbench optimum --preset presets/lqr/dean.json\n"
            "pgbench optimum --restarts 2 --evaluations 5000 -o optimum.json"},
    Command{"estimate", "estimate the gradient repeatedly at a fixed controller (mean, covariance, dump)",
            setup_estimate, "pgbench estimate --method vpg --gains 30.6,7.77,0.45,1.72 --repeats 100"},
    Command{"sweep", "run many experiments (a sweep file and/or --set axes) as one job list", setup_sweep,
            "pgbench sweep presets/ci-sweep.json -o results/ci\n"
            "pgbench sweep --preset presets/quick.json --set updater.name=gd,rprop -o results/pair\n"
            "pgbench sweep presets/paper/sweep.json --shard 0/4 -o results/paper"},
    Command{"merge", "merge the job files of a sharded sweep into its results", setup_merge,
            "pgbench merge results/paper"},
    Command{"tune",
            "tune every method on the same number of configurations, extending a grid whose best value is at "
            "its edge",
            setup_tune, "pgbench tune presets/lqr/tune-double-integrator.json -o results/tune-di"},
    Command{"report",
            "turn a sweep's result files (or one train result) into Markdown with tables, figures and checked findings",
            setup_report,
            "pgbench report my-sweep                  # my-sweep/report.md, figures in my-sweep/figures\n"
            "pgbench report vpg.json                  # one train result: vpg-report.md, figures/vpg-curves.svg\n"
            "pgbench report results/paper -o docs/reproduction.md --figures docs/figures\n"
            "pgbench report results/beyond --beyond --tuning results/beyond-tuning"},
    Command{"compare", "compare result files for regressions: exact numbers or tests across repeats", setup_compare,
            "pgbench compare results/ci tests/golden/ci-sweep --mode exact   # NEW first, then the REFERENCE\n"
            "pgbench compare new.json old.json --mode stat"},
    Command{"validate", "check a preset (and --set overrides) without running it", setup_validate,
            "pgbench validate presets/quick.json --set plant.noise_level=0.05"},
    Command{"config", "print the resolved configuration, or the reference of every key", setup_config,
            "pgbench config --preset presets/quick.json\npgbench config --reference"},
    Command{"list", "list the registered plants, estimators and updaters", setup_list, "pgbench list"},
};
}  // namespace

std::span<const Command> commands() { return kCommands; }

void add_config_options(CLI::App& app, ConfigOptions& o) {
  app.add_option("--preset", o.preset, "JSON preset file (keys: docs/presets.md); - reads standard input");
  app.add_option("--set", o.sets, "override a key, e.g. --set plant.noise_level=0.05 (repeatable)")
      ->take_all()
      ->expected(1);
}

Json read_preset(const std::string& path) {
  // standard input is read once: a second read (validate's look at the file, then its check)
  // gets the same text
  static std::optional<std::string> stdin_text;
  if (path == "-" && !stdin_text) stdin_text = read_input_file("/dev/stdin");
  const Json j = path == "-" ? parse_json_text(*stdin_text, "stdin") : read_json_file(path);
  if (path == "-")
    require_kind(j, FileKind::kPreset, "stdin", "FILE");
  else
    require_kind(j, FileKind::kPreset, path);
  return j;
}

Config build_config(const ConfigOptions& o, const std::function<void(Config&)>& apply_flags, Use use) {
  std::vector<std::string> warnings;
  Config cfg;
  if (!o.base.is_null()) apply_json(o.base, cfg, "--from", &warnings);
  if (!o.preset.empty()) apply_json(read_preset(o.preset), cfg, o.preset == "-" ? "stdin" : o.preset, &warnings);
  try {
    for (const auto& s : o.sets) apply_set(s, cfg, &warnings);
    for (const auto& w : warnings) spdlog::warn("{}", w);
    if (apply_flags) apply_flags(cfg);
    resolve(cfg);
    validate(cfg, use);
  } catch (const ConfigError& e) {
    // --set k=v1,v2 is an axis of a sweep, and a single run takes one value: a key that is not a
    // number (updater.name=gd,rprop) is refused only here, after apply_set (which says so for a
    // number)
    const std::string what = e.what();
    if (what.find("`pgbench sweep --set`") != std::string::npos) throw;
    for (const auto& s : o.sets) {
      const auto eq = s.find('=');
      if (eq == std::string::npos || s.find(',', eq) == std::string::npos) continue;
      if (what.find(key_pointer(s.substr(0, eq))) != std::string::npos)
        throw ConfigError("--set " + s + ": " + what +
                          "; a list of values (key=v1,v2,...) is an axis of `pgbench sweep --set`, while this "
                          "command runs one value");
    }
    throw;
  }
  spdlog::debug("config: defaults{}{}{}{}, then the command's flags; resolved: {}", o.base.is_null() ? "" : " < --from",
                o.preset.empty() ? "" : " < " + o.preset, o.sets.empty() ? "" : " < --set ",
                join_names(o.sets, " --set "), echo_json(cfg).dump());
  return cfg;
}

LearnedController read_learned(const std::string& file, int repeat) {
  const ResultFile r = read_result_file(file);
  if (repeat < 0 || static_cast<std::size_t>(repeat) >= r.runs.size())
    throw ConfigError(file + ": --repeat " + std::to_string(repeat) + ": the result has " +
                      std::to_string(r.runs.size()) + " repeats (0 .. " + std::to_string(r.runs.size() - 1) + ")");
  const RunResult& run = r.runs[static_cast<std::size_t>(repeat)].run;
  LearnedController c;
  c.repeat = repeat;
  c.config = r.doc.at("config");
  c.gains = r.layout.gains_of(run.final_params);
  c.offset = run.final_offset;
  if (!c.gains.allFinite() || !c.offset.allFinite())
    throw ConfigError(file + ": /runs/" + std::to_string(repeat) + "/final: a non-finite value (the run diverged)");
  return c;
}

std::optional<LearnedController> learned_controller(const CLI::App& sub, const std::string& command,
                                                    const std::string& from, int repeat, ConfigOptions& config) {
  if (from.empty()) {
    if (!sub.count("--gains"))
      throw UsageError(command + ": give the controller with --gains, or a result file with --from");
    if (sub.count("--repeat")) throw UsageError(command + ": --repeat chooses a repeat of --from's result");
    return std::nullopt;
  }
  for (const char* flag : {"--gains", "--offset"})
    if (sub.get_option_no_throw(flag) && sub.count(flag))
      throw UsageError(command + ": --from takes the controller from " + from + "; drop " + flag);
  LearnedController c = read_learned(from, repeat);
  config.base = c.config;
  return c;
}

void add_controller_options(CLI::App& sub, ControllerOptions& o, const std::string& from_use,
                            const std::string& repeat_use) {
  sub.add_option("--gains", o.gains,
                 "controller gains K, one per action and state component, row-major, states in `pgbench list` order");
  sub.add_option("--from", o.from, "a train result (or a sweep's experiment file): " + from_use);
  sub.add_option("--repeat", o.repeat, "with --from: the repeat whose final controller " + repeat_use)
      ->check(CLI::NonNegativeNumber);
}

Vec controller_gains(const ControllerOptions& o, const std::optional<LearnedController>& learned,
                     const ParamLayout& layout, const std::string& plant) {
  const Vec gains = learned ? learned->gains : parse_gains(o.gains, layout, plant);
  if (static_cast<std::size_t>(gains.size()) != layout.gains())
    throw ConfigError("--from " + o.from + ": " + std::to_string(gains.size()) + " gains, while plant " + plant +
                      " has " + std::to_string(layout.gains()));
  if (learned && learned->offset.size() > 0 && static_cast<std::size_t>(learned->offset.size()) != layout.action_dim)
    throw ConfigError("--from " + o.from + ": " + std::to_string(learned->offset.size()) +
                      " offset values, while plant " + plant + " has " + std::to_string(layout.action_dim) +
                      " actions");
  return gains;
}

void set_key(Config& cfg, const std::string& pointer, const Json& value, const std::string& flag) {
  const auto keys = config_keys(cfg);
  if (std::find(keys.begin(), keys.end(), pointer) == keys.end())
    throw ConfigError(flag + ": plant " + cfg.plant.name + " has no " + pointer);
  Json patch = Json::object();
  patch[Json::json_pointer(pointer)] = value;
  apply_json(patch, cfg, flag);
}

std::vector<double> parse_numbers(const std::string& text, const std::string& flag, std::size_t count,
                                  const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  const auto bad = [&] {
    return ConfigError(flag + " " + text + ": expected " + std::to_string(count) +
                       " finite numbers separated by commas (" + what + ")");
  };
  while (std::getline(ss, item, ',')) {
    double x = 0.0;
    const char* b = item.data();
    const char* e = b + item.size();
    while (b < e && *b == ' ') ++b;
    const auto res = std::from_chars(b, e, x);
    if (res.ec != std::errc() || res.ptr != e || !std::isfinite(x) || v.size() >= count) throw bad();
    v.push_back(x);
  }
  if (v.size() != count) throw bad();
  return v;
}

Vec parse_gains(const std::string& text, const ParamLayout& layout, const std::string& plant) {
  const auto g = parse_numbers(text, "--gains", layout.gains(),
                               "the gains of plant " + plant + ": " + std::to_string(layout.action_dim) + " action x " +
                                   std::to_string(layout.state_dim) + " states, row-major");
  return Eigen::Map<const Vec>(g.data(), layout.gains_i());
}

State parse_state(const std::string& text, const PlantSpec& spec, const std::string& plant) {
  return parse_numbers(text, "--state", spec.state_dim(), "the state of plant " + plant + ": " + state_header(spec));
}

std::string state_header(const PlantSpec& spec) { return join_names(spec.state_names, ","); }

std::vector<State> read_starts_csv(const std::string& path, const PlantSpec& spec) {
  std::istringstream in(read_input_file(path));
  std::string line;
  const std::string header = state_header(spec);
  if (!std::getline(in, line)) throw ConfigError(path + ": empty file (expected a header)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != header) throw ConfigError(path + ":1: expected the header " + header + ", got \"" + line + "\"");
  std::vector<State> starts;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    try {
      starts.push_back(parse_numbers(line, "row", spec.state_dim(), header));
    } catch (const ConfigError&) {
      throw ConfigError(path + ":" + std::to_string(lineno) + ": expected " + std::to_string(spec.state_dim()) +
                        " finite numbers, got \"" + line + "\"");
    }
  }
  if (starts.empty()) throw ConfigError(path + ": no start states");
  return starts;
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double x = 0.0;
        const char* b = text.data();
        const char* e = b + text.size();
        if (b < e && *b == '+') ++b;
        const auto res = std::from_chars(b, e, x);
        if (res.ec == std::errc::result_out_of_range) return "\"" + text + "\" is out of range for a number";
        if (res.ec != std::errc() || res.ptr != e) return "";  // not a number: CLI11's conversion says so
        if (!std::isfinite(x)) return "\"" + text + "\" is not a finite number";
        return "";
      },
      "", "finite");
}

void set_argv(int argc, char** argv) { g_argv.assign(argv, argv + argc); }

void record_external(RunContext& ctx, const Config& cfg) {
  if (find_method(cfg.estimator.method).kind != MethodKind::kExternal) return;
  const std::string& command = cfg.section<ExternalConfig>("external").command;
  for (const auto& p : ctx.external)
    if (p.command == command) return;
  ctx.external.push_back(external_program(command));
}

RunContext make_context(int threads) {
  RunContext c;
  c.argv = g_argv;
  c.threads = threads;
  c.started_utc = utc_now_iso8601();
  spdlog::debug("run: pgbench {} ({}), SIMD code path {}, {} thread{}, started {}", build::kVersion, build::kGitCommit,
                simd_code_path(), threads, threads == 1 ? "" : "s", c.started_utc);
  return c;
}

namespace {
// "COMMAND: WHERE failed: MESSAGE", one line per failure
std::string failure_lines(const std::string& command, const std::vector<FailedRepeat>& failed) {
  std::string lines;
  for (const auto& f : failed)
    lines += (lines.empty() ? "" : "\n") + command + ": " + f.where + " failed: " + f.fault.message;
  return lines;
}
}  // namespace

void raise_job_failures(const std::string& command, const std::vector<JobFailure>& failed, std::size_t finished,
                        const std::filesystem::path& dir) {
  if (failed.empty()) return;
  std::vector<FailedRepeat> v;
  for (const auto& f : failed) v.push_back({"job " + f.id, f.fault});
  throw MethodFailed(failure_lines(command, v) + "\n" + command + ": " + std::to_string(failed.size()) + " job" +
                         (failed.size() == 1 ? "" : "s") + " failed and " + std::to_string(finished) +
                         " finished, kept in " + (dir / "jobs").string() +
                         "; the same command runs the failed ones again",
                     failed.front().fault.exit_code());
}

void raise_failures(const std::string& command, const std::vector<FailedRepeat>& failed) {
  if (failed.empty()) return;
  throw MethodFailed(failure_lines(command, failed), failed.front().fault.exit_code());
}

}  // namespace pgbench::cli
