// libFuzzer target: the reader of `pgbench tune`'s picks files (io/tune_picks.hpp).
#include <algorithm>

#include "config/load.hpp"
#include "fuzz_reader.hpp"
#include "io/tune_picks.hpp"

PGBENCH_FUZZ_READER({
  const pgbench::TunePicks p = pgbench::parse_tune_picks(pgbench::parse_json_text(text, "fuzz"), "fuzz");
  for (const auto& m : p.methods) {
    // what the reader promises: a pick on its grid, one value per key, a grid of `configurations`
    if (m.pick.values.size() != m.keys.size() || m.keys.empty()) std::abort();
    if (static_cast<std::size_t>(m.configurations) != pgbench::grid_size(m.keys)) std::abort();
    for (std::size_t i = 0; i < m.keys.size(); ++i)
      if (std::find(m.keys[i].values.begin(), m.keys[i].values.end(), m.pick.values[i]) == m.keys[i].values.end())
        std::abort();
  }
})
