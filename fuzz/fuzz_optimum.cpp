// libFuzzer target: the reader of `pgbench optimum` results (io/optimum_file.hpp).
#include "config/load.hpp"
#include "fuzz_reader.hpp"
#include "io/optimum_file.hpp"

PGBENCH_FUZZ_READER({
  const pgbench::OptimumFile o = pgbench::parse_optimum(pgbench::parse_json_text(text, "fuzz"), "fuzz");
  if (o.costs.size() != static_cast<std::size_t>(o.config.protocol.repeats)) std::abort();
})
