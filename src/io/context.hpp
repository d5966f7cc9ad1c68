#pragma once
// The `context` block that opens every JSON result file: where and how it was made. It is the
// only part of a result that may differ between two runs of the same command.
#include <string>
#include <vector>

#include "io/output.hpp"

namespace pgbench {

struct RunContext {
  std::vector<std::string> argv;
  int threads = 1;
  std::string started_utc;  // ISO 8601
  double wall_time_s = 0.0;
};

std::string utc_now_iso8601();
Json context_json(const RunContext& c);

}  // namespace pgbench
