#pragma once
// SIGINT/SIGTERM for long runs (train, sweep): the first signal asks the run to stop at the next
// job or evaluation-point boundary (workers read stop_flag()); a second one ends the process at
// once with exit code 130. Finished work is the caller's to keep; the stop flag never throws.
#include <atomic>

namespace pgbench {

// Installs the handlers (idempotent) and returns the flag they set.
const std::atomic<bool>* install_stop_handlers();

// True once SIGINT or SIGTERM has arrived (after install_stop_handlers()).
bool stop_requested();

}  // namespace pgbench
