#include "io/jobfile.hpp"

#include <cmath>
#include <limits>

#include "config/load.hpp"
#include "core/error.hpp"
#include "core/input.hpp"
#include "io/checked_json.hpp"
#include "io/context.hpp"
#include "io/envelope.hpp"
#include "io/result_file.hpp"
#include "registry/registry.hpp"

namespace pgbench {
namespace {

Json exact(double x) { return std::isfinite(x) ? Json(x) : Json(format_double(x)); }

Json exact_array(const Vec& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(exact(v(i)));
  return a;
}

Vec vec_from(const JsonIn& a) {
  const std::size_t n = a.array();
  if (n == 0) a.fail("expected a non-empty array of numbers");
  Vec v(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) v(static_cast<Eigen::Index>(i)) = a[i].exact_number();
  return v;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view text, std::uint64_t h) {
  for (const char ch : text) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hex64(std::uint64_t h) {
  static const char digits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) s[static_cast<std::size_t>(i)] = digits[h & 0xf];
  return s;
}

std::string job_config_hash(const Config& cfg, int repeat) {
  return hex64(
      fnv1a64(std::string(kJobFormatV1) + "\n" + echo_json(cfg).dump() + "\nrepeat " + std::to_string(repeat)));
}

Json run_to_json(const RunResult& r) {
  Json j;
  j["repeat"] = r.repeat;
  j["seed"] = r.seed;
  j["initial"] = exact_array(r.initial_params);
  j["final"] = exact_array(r.final_params);
  if (r.final_offset.size() > 0) j["final_offset"] = exact_array(r.final_offset);
  j["diverged"] = r.diverged;
  j["diverged_at_episode"] = r.diverged_at_episode;
  j["updates"] = r.updates;
  j["episodes_used"] = r.episodes_used;
  j["eval_episodes"] = r.eval_episodes;
  Json costs = Json::array();
  for (const double c : r.eval_costs) costs.push_back(exact(c));
  j["eval_costs"] = costs;
  return j;
}

RunResult run_from_json(const JsonIn& j) {
  j.object({"repeat", "seed", "initial", "final", "final_offset", "diverged", "diverged_at_episode", "updates",
            "episodes_used", "eval_episodes", "eval_costs"});
  RunResult r;
  r.repeat = j.at("repeat").int_in(0, std::numeric_limits<int>::max());
  r.seed = j.at("seed").uint64();
  r.initial_params = vec_from(j.at("initial"));
  r.final_params = vec_from(j.at("final"));
  if (const auto o = j.find("final_offset")) r.final_offset = vec_from(*o);
  r.diverged = j.at("diverged").boolean();
  r.diverged_at_episode = j.at("diverged_at_episode").int_in(-1, std::numeric_limits<int>::max());
  r.updates = j.at("updates").int_in(0, std::numeric_limits<int>::max());
  r.episodes_used = j.at("episodes_used").int_in(0, std::numeric_limits<int>::max());
  const std::size_t n = j.at("eval_episodes").array();
  for (std::size_t i = 0; i < n; ++i)
    r.eval_episodes.push_back(j.at("eval_episodes")[i].int_in(0, std::numeric_limits<int>::max()));
  j.at("eval_costs").array(n);
  for (std::size_t i = 0; i < n; ++i) r.eval_costs.push_back(j.at("eval_costs")[i].exact_number());
  return r;
}

std::string job_file_text(const JobRecord& job, const RunContext& ctx) {
  Json j = envelope(FileKind::kJobFile);
  j["id"] = job.id;
  j["experiment"] = job.experiment;
  j["repeat"] = job.repeat;
  j["config_hash"] = job.config_hash;
  j["sweep_hash"] = job.sweep_hash;
  RunContext c = ctx;
  c.wall_time_s = job.wall_time_s;
  j["context"] = context_json(c);
  j["run"] = run_to_json(job.run);
  return dump_json(j);
}

std::optional<JobRecord> read_job_file(const std::filesystem::path& path, std::string& why) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    why = "no job file";
    return std::nullopt;
  }
  std::string text;
  try {
    text = read_input_file(path.string());
  } catch (const std::exception& e) {
    why = e.what();
    return std::nullopt;
  }
  return parse_job_text(text, path.string(), why);
}

std::optional<JobRecord> parse_job_text(const std::string& text, const std::string& source, std::string& why) {
  const Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    why = "not valid JSON (a truncated or corrupt file)";
    return std::nullopt;
  }
  try {
    const JsonIn root(j, source);
    if (read_envelope(root, FileKind::kJobFile, {{kJobFormatV1, 1}}) == 0) {
      why = "not a job file (no kind \"job\" nor format " + std::string(kJobFormatV1) + ")";
      return std::nullopt;
    }
    root.object({"kind", "schema_version", "format", "id", "experiment", "repeat", "config_hash", "sweep_hash",
                 "context", "run"});
    JobRecord r;
    r.id = root.at("id").string();
    r.experiment = root.at("experiment").string();
    r.repeat = root.at("repeat").int_in(0, std::numeric_limits<int>::max());
    r.config_hash = root.at("config_hash").string();
    r.sweep_hash = root.at("sweep_hash").string();
    const JsonIn ctx = root.at("context");
    check_context(ctx, false);
    if (const auto w = ctx.find("wall_time_s")) r.wall_time_s = w->number();
    if (const auto g = ctx.find("git_commit")) r.git_commit = g->string();
    r.run = run_from_json(root.at("run"));
    if (r.run.repeat != r.repeat) root.at("run").at("repeat").fail("differs from /repeat");
    return r;
  } catch (const ConfigError& e) {
    why = std::string("incomplete job file: ") + e.what();
    return std::nullopt;
  }
}

std::optional<JobRecord> read_job_for(const std::filesystem::path& path, const Config& cfg, std::string& why) {
  auto rec = read_job_file(path, why);
  if (!rec) return std::nullopt;
  try {
    const Json dummy;
    const std::string source = path.string();
    const auto plant = make_plant(cfg);
    const ParamLayout layout = param_layout(cfg, *plant);
    check_run(rec->run, cfg, layout, method_has_offset(cfg, layout), JsonIn(dummy, source, "/run"));
  } catch (const ConfigError& e) {
    std::string what = e.what();
    if (what.rfind(path.string() + ": ", 0) == 0) what = what.substr(path.string().size() + 2);  // named already
    why = "does not fit its config: " + what;
    return std::nullopt;
  }
  return rec;
}

bool is_temporary_name(const std::string& filename) {
  const auto pos = filename.rfind(".tmp.");
  if (pos == std::string::npos || pos + 5 >= filename.size()) return false;
  // "<pid>.<n>": digits and dots (write_output's counter), starting with a digit
  for (std::size_t i = pos + 5; i < filename.size(); ++i)
    if ((filename[i] < '0' || filename[i] > '9') && filename[i] != '.') return false;
  return filename[pos + 5] != '.';
}

std::size_t remove_stale_temporaries(const std::filesystem::path& dir, std::chrono::seconds age) {
  namespace fs = std::filesystem;
  std::size_t removed = 0;
  const auto now = fs::file_time_type::clock::now();
  auto scan = [&](const fs::path& d, int depth, auto& self) -> void {
    std::error_code ec;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code e2;
      if (it->is_directory(e2)) {
        if (depth > 0) self(it->path(), depth - 1, self);
      } else if (is_temporary_name(it->path().filename().string())) {
        const auto t = fs::last_write_time(it->path(), e2);
        if (!e2 && now - t > age && fs::remove(it->path(), e2)) ++removed;
      }
    }
  };
  scan(dir, 2, scan);
  return removed;
}

}  // namespace pgbench
