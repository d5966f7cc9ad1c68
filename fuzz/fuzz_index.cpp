// libFuzzer target: the sweep-index reader (io/sweep_index.hpp).
#include "config/load.hpp"
#include "fuzz_reader.hpp"
#include "io/sweep_index.hpp"

PGBENCH_FUZZ_READER({
  const pgbench::SweepIndex ix = pgbench::parse_sweep_index(pgbench::parse_json_text(text, "fuzz"), "fuzz");
  for (const auto& e : ix.experiments)
    if (e.file != e.name + ".json" || e.file.find('/') != std::string::npos) std::abort();
})
