#pragma once
// Progress of a job list on stderr: a redrawn status line (jobs done, episodes per second,
// ETA) when stderr is a terminal; nothing otherwise (callers then log one line per job).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

namespace pgbench {

bool stderr_is_terminal();

class Progress {
 public:
  Progress(std::string label, std::size_t jobs, std::int64_t episodes);
  std::atomic<std::int64_t>& episodes() { return episodes_; }
  void job_done() { jobs_done_.fetch_add(1); }
  void draw();    // redraw the line (terminal only)
  void finish();  // final line and newline (terminal only)
  double elapsed_s() const;

 private:
  std::string label_;
  std::size_t jobs_;
  std::int64_t total_episodes_;
  std::atomic<std::int64_t> episodes_{0};
  std::atomic<std::size_t> jobs_done_{0};
  std::chrono::steady_clock::time_point start_;
  bool enabled_;
};

}  // namespace pgbench
