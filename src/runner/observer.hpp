#pragma once
// What a long run tells whoever watches it: a count of finished training episodes, finished
// units of work and warnings. The library reports through an Observer and never logs or prints
// itself; the command line implements it with its log and progress line (cli/progress.hpp).
// Every method may be called from worker threads at once.
#include <atomic>
#include <cstdint>
#include <string>

namespace pgbench {

class Observer {
 public:
  virtual ~Observer() = default;
  // Training episodes finished so far: workers add to it as they go, for progress displays.
  std::atomic<std::int64_t>& episodes() { return episodes_; }
  // One job finished (a repeat of `train`, a job of `sweep`).
  virtual void job_done() {}
  // A line about a finished piece of work, e.g. "repeat 3 done: initial -338.1, final -127.8".
  virtual void done(const std::string& line) { (void)line; }
  // Something the user should know that does not stop the run.
  virtual void warning(const std::string& line) { (void)line; }
  // A line an external method's program wrote to its stderr, in the repeat it serves.
  virtual void method_log(int repeat, const std::string& line) {
    (void)repeat;
    (void)line;
  }
  // Called about every 250 ms by the thread that waits for the workers.
  virtual void tick() {}

 private:
  std::atomic<std::int64_t> episodes_{0};
};

}  // namespace pgbench
