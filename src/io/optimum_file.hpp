#pragma once
// The one reader of `pgbench optimum` result files (report --optimum): checked against the
// schema cli/optimum.cpp writes and against the config the file echoes (gain counts, one entry
// per repeat). Errors name the file and the JSON pointer (ConfigError, exit 65).
#include <string>
#include <vector>

#include "io/result_file.hpp"

namespace pgbench {

struct OptimumFile {
  std::string source;
  Json config_doc;  // the echoed config (checked: the whole resolved config)
  Config config;
  bool exact = false;                 // the LQR's closed form: one cost for every repeat
  std::vector<double> costs;          // per repeat: the best test cost (a return) found
  int restarts = 0, evaluations = 0;  // the search's budget (not exact)
};

OptimumFile read_optimum_file(const std::string& path);
OptimumFile parse_optimum(const Json& doc, const std::string& source);

}  // namespace pgbench
