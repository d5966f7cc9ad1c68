#include "io/context.hpp"

#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <thread>

#include "core/simd.hpp"
#include "io/checked_json.hpp"
#include "io/jobfile.hpp"
#include "pgbench/build_info.hpp"

namespace pgbench {

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {
// "AMD EPYC 7B13" from /proc/cpuinfo's first "model name" line; "" where there is none (arm64)
std::string read_cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) break;
    const auto start = line.find_first_not_of(" \t", colon + 1);
    return start == std::string::npos ? "" : line.substr(start);
  }
  return "";
}
// read once: a sweep writes a context into every job file
const std::string& cpu_model() {
  static const std::string model = read_cpu_model();
  return model;
}
}  // namespace

ExternalProgram external_program(const std::string& command) {
  ExternalProgram p;
  p.command = command;
  // the script an interpreter runs ("python3 my_method.py --config c.json"), else the program
  // itself ("./my_method"): the first word after an interpreter that names a file, else the first
  std::istringstream words(command);
  std::vector<std::string> w;
  for (std::string s; words >> s;) w.push_back(s);
  const auto is_file = [](const std::string& s) {
    std::error_code ec;
    return std::filesystem::is_regular_file(s, ec);
  };
  if (!w.empty()) {
    const std::string base = std::filesystem::path(w[0]).filename().string();
    bool interpreter = false;
    for (const char* name : {"python", "perl", "ruby", "node", "Rscript", "julia", "bash", "sh", "octave", "matlab"})
      interpreter = interpreter || base.rfind(name, 0) == 0;
    if (interpreter) {
      for (std::size_t i = 1; i < w.size() && p.script.empty(); ++i)
        if (w[i][0] != '-' && is_file(w[i])) p.script = w[i];
    } else if (is_file(w[0])) {
      p.script = w[0];
    }
  }
  if (!p.script.empty()) {
    std::ifstream in(p.script, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
    p.script_fnv1a64 = hex;
  }
  return p;
}

Json context_json(const RunContext& c) {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  Json j;
  j["pgbench_version"] = build::kVersion;
  j["git_commit"] = build::kGitCommit;
  j["compiler"] = std::string("gcc-compatible ") + __VERSION__;
  j["build_type"] = build::kBuildType;
  j["date"] = c.started_utc;
  j["host"] = host;
  j["threads"] = c.threads;
  j["argv"] = c.argv;
  j["wall_time_s"] = c.wall_time_s;
  if (c.summed_jobs > 0) j["summed_jobs"] = c.summed_jobs;
  if (!c.external.empty()) {
    Json programs = Json::array();
    for (const auto& p : c.external) {
      Json e;
      e["command"] = p.command;
      if (!p.script.empty()) {
        e["script"] = p.script;
        e["script_fnv1a64"] = p.script_fnv1a64;
      }
      programs.push_back(e);
    }
    j["external"] = programs;
  }
  j["cpu"] = cpu_model();
  j["cores"] = static_cast<int>(std::thread::hardware_concurrency());
  j["simd_path"] = simd_code_path();
  return j;
}

void check_context(const JsonIn& at, bool complete) {
  at.object({"pgbench_version", "git_commit", "compiler", "build_type", "date", "host", "threads", "argv",
             "wall_time_s", "summed_jobs", "external", "cpu", "cores", "simd_path"});
  if (const auto programs = at.find("external"))
    for (std::size_t i = 0, n = programs->array(); i < n; ++i) {
      const JsonIn p = (*programs)[i];
      p.object({"command", "script", "script_fnv1a64"});
      p.at("command").string();
      if (const auto s = p.find("script")) s->string();
      if (const auto h = p.find("script_fnv1a64")) h->string();
    }
  // a key every version writes: required when `complete`, else checked when present
  const auto member = [&](const char* k) { return complete ? std::optional<JsonIn>(at.at(k)) : at.find(k); };
  for (const char* k : {"pgbench_version", "git_commit", "compiler", "build_type", "date", "host"})
    if (const auto v = member(k)) v->string();
  for (const char* k : {"cpu", "simd_path"})
    if (const auto v = at.find(k)) v->string();
  if (const auto v = at.find("cores")) v->int_in(0, 1 << 20);
  if (const auto v = at.find("summed_jobs")) v->int_in(1, std::numeric_limits<int>::max());
  if (const auto threads = member("threads")) threads->int_in(0, 1 << 20);
  if (const auto argv = member("argv")) argv->strings();
  if (const auto wall = member("wall_time_s"); wall && wall->number() < 0) wall->fail("expected a non-negative number");
}

}  // namespace pgbench
