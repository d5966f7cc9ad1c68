#include "io/context.hpp"

#include <unistd.h>

#include <ctime>
#include <fstream>
#include <limits>
#include <optional>
#include <thread>

#include "core/simd.hpp"
#include "io/checked_json.hpp"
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
  j["cpu"] = cpu_model();
  j["cores"] = static_cast<int>(std::thread::hardware_concurrency());
  j["simd_path"] = simd_code_path();
  return j;
}

void check_context(const JsonIn& at, bool complete) {
  at.object({"pgbench_version", "git_commit", "compiler", "build_type", "date", "host", "threads", "argv",
             "wall_time_s", "summed_jobs", "cpu", "cores", "simd_path"});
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
