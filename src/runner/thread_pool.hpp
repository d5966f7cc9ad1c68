#pragma once
// Runs independent jobs 0..n-1 on a fixed number of worker threads. Jobs write their results
// into slots indexed by job number, so the gathered output is in index order whatever the
// schedule. The calling thread waits and calls `tick` about every `tick_ms` until all are done.
// Once `*stop` is true (see runner/signals.hpp) no further job is handed out; jobs already
// running finish (or stop themselves) and parallel_for returns normally.
#include <atomic>
#include <cstddef>
#include <functional>

namespace pgbench {

// Number of hardware threads (at least 1).
int hardware_threads();

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& job,
                  const std::function<void()>& tick = {}, int tick_ms = 250, const std::atomic<bool>* stop = nullptr);

}  // namespace pgbench
