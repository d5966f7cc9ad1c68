#include "io/context.hpp"

#include <unistd.h>

#include <ctime>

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
  return j;
}

}  // namespace pgbench
