#pragma once
// SIGINT/SIGTERM for long runs (train, sweep): the first signal asks the run to stop at the next
// job or evaluation-point boundary (workers read stop_flag()); a second one ends the process at
// once with exit code 130. Finished work is the caller's to keep; the stop flag never throws.
// The programs of external methods run in process groups of their own (runner/child), which a
// terminal's signals do not reach; the second signal ends those groups (SIGKILL) before pgbench.
#include <sys/types.h>

#include <atomic>

namespace pgbench {

// Installs the handlers (idempotent) and returns the flag they set.
const std::atomic<bool>* install_stop_handlers();

// True once SIGINT or SIGTERM has arrived (after install_stop_handlers()).
bool stop_requested();

// A process group that a quit at once must end (at most kMaxChildGroups at a time; any more
// are ended only by their owner). Unregister it before its leader is reaped, so that a reused
// process ID is never signalled.
inline constexpr int kMaxChildGroups = 1024;
void register_child_group(pid_t pgid);
void unregister_child_group(pid_t pgid);

}  // namespace pgbench
