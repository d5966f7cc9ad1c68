// libFuzzer target: the result-file reader (io/result_file.hpp).
#include "config/load.hpp"
#include "fuzz_reader.hpp"
#include "io/result_file.hpp"

PGBENCH_FUZZ_READER({
  const pgbench::ResultFile f = pgbench::parse_result(pgbench::parse_json_text(text, "fuzz"), "fuzz");
  // what it promises: one run per repeat, each of the layout's size, curves of the protocol's length
  for (const auto& r : f.runs)
    if (static_cast<std::size_t>(r.run.final_params.size()) != f.layout.size() ||
        r.run.eval_costs.size() != f.curve.size())
      std::abort();
})
