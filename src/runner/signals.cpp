#include "runner/signals.hpp"

#include <unistd.h>

#include <csignal>

namespace pgbench {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag is set from a signal handler");
std::atomic<pid_t> g_groups[kMaxChildGroups];  // 0: a free slot
static_assert(std::atomic<pid_t>::is_always_lock_free, "the groups are read from a signal handler");

extern "C" void on_stop_signal(int) {
  if (g_stop.exchange(true)) {  // the second signal: at once, with the programs pgbench started
    for (auto& g : g_groups)
      if (const pid_t pgid = g.load(); pgid > 0) kill(-pgid, SIGKILL);
    _exit(130);
  }
  static const char msg[] =
      "\npgbench: stopping at the next job or evaluation boundary (finished jobs are kept); "
      "interrupt again to quit at once\n";
  const auto unused = write(STDERR_FILENO, msg, sizeof msg - 1);
  (void)unused;
}

}  // namespace

const std::atomic<bool>* install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return &g_stop;
}

bool stop_requested() { return g_stop.load(); }

void register_child_group(pid_t pgid) {
  for (auto& g : g_groups) {
    pid_t free_slot = 0;
    if (g.compare_exchange_strong(free_slot, pgid)) return;
  }
}

void unregister_child_group(pid_t pgid) {
  for (auto& g : g_groups) {
    pid_t mine = pgid;
    if (g.compare_exchange_strong(mine, 0)) return;
  }
}

}  // namespace pgbench
