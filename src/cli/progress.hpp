#pragma once
// The command line's Observer: a redrawn status line on stderr (jobs done, episodes per second,
// ETA) when stderr is a terminal, and otherwise one log line per finished piece of work;
// warnings always go to the log.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

#include "runner/observer.hpp"

namespace pgbench {

bool stderr_is_terminal();

// Logs what it is told: done() lines as info, warnings as warnings.
class LogObserver final : public Observer {
 public:
  void done(const std::string& line) override;
  void warning(const std::string& line) override;
  void method_log(int repeat, const std::string& line) override;
};

class Progress final : public Observer {
 public:
  Progress(std::string label, std::size_t jobs, std::int64_t episodes);
  void job_done() override { jobs_done_.fetch_add(1); }
  void done(const std::string& line) override;
  void warning(const std::string& line) override;
  // "repeat 3: LINE" at info level (the program's stderr, passed through)
  void method_log(int repeat, const std::string& line) override;
  void tick() override { draw(); }
  void draw();    // redraw the line (terminal only)
  void finish();  // final line and newline (terminal only)
  double elapsed_s() const;

 private:
  std::string label_;
  std::size_t jobs_;
  std::int64_t total_episodes_;
  std::atomic<std::size_t> jobs_done_{0};
  std::chrono::steady_clock::time_point start_;
  bool enabled_;
};

}  // namespace pgbench
