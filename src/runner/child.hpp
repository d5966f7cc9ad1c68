#pragma once
// A program pgbench talks to in lines (issue 27: a researcher's method behind a JSON-lines
// protocol): COMMAND runs through /bin/sh -c in a process group of its own, its stdin takes
// pgbench's requests, its stdout gives one reply line per request, and its stderr is handed line
// by line to a callback (the CLI logs it, prefixed by the repeat). Every wait is bounded by a
// deadline and watches all three pipes at once, so a child that floods stderr, or reads its
// stdin only after writing, never deadlocks pgbench. Nothing here throws: each call returns
// what happened. Destroying a Child ends its whole process group (SIGTERM, then SIGKILL after
// a grace period) and reaps it, so no process is left behind, also when the child hangs.
#include <sys/types.h>

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>

namespace pgbench {

class Child {
 public:
  using LineSink = std::function<void(const std::string& line)>;
  // The longest line either way; a longer reply is a fault, never buffered without bound.
  static constexpr std::size_t kMaxLine = 64u << 20;

  enum class Status {
    kOk,
    kTimeout,      // no complete line (or the request not taken) within the timeout
    kExited,       // the child exited or closed its stdout: what() says how
    kStopped,      // *stop became true (SIGINT/SIGTERM): the caller ends the run
    kLineTooLong,  // a reply line beyond kMaxLine
    kNotStarted,   // the command could not be started
  };

  // Starts `command` in `folder` ("" for the current one); on_stderr gets each stderr line
  // (without its newline; may be empty: stderr is read and dropped). `stop`, when set, is
  // watched during every wait.
  Child(const std::string& command, const std::string& folder, LineSink on_stderr,
        const std::atomic<bool>* stop = nullptr);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Writes `line` and a newline to the child's stdin, waiting at most timeout_s for it to be
  // taken (draining stdout and stderr meanwhile).
  Status send(const std::string& line, double timeout_s);
  // The next line of the child's stdout, waiting at most timeout_s.
  Status receive(std::string& line, double timeout_s);
  // The end of a conversation: closes the child's stdin and waits at most timeout_s for it to
  // exit (what it still writes to stdout is dropped): kExited, with exit_code() saying how, or
  // kTimeout / kStopped. The caller then calls terminate() (or lets the destructor).
  Status finish(double timeout_s);
  // Ends the process group and reaps the child (idempotent; the destructor calls it).
  void terminate();
  // The exit status once the child has exited normally (after kExited); -1 when it has not, or
  // was killed by a signal.
  int exit_code() const { return exit_code_; }

  pid_t pid() const { return pid_; }
  // What the last non-kOk status was about: "exited with status 3", "killed by signal 9",
  // "no reply within 2 s", "could not start /bin/sh: ...".
  const std::string& what() const { return what_; }

 private:
  // Waits until `done()` holds, the deadline passes, the child ends or *stop is set, reading
  // stdout into out_buf_ and stderr into err_buf_ (handing its lines on), and writing pending_
  // to stdin.
  Status pump(double timeout_s, const std::function<bool()>& done);
  void drain_stderr(bool flush_partial);
  void note_exit();

  pid_t pid_ = -1;
  int in_ = -1, out_ = -1, err_ = -1;
  std::string out_buf_, err_buf_, pending_;
  bool out_closed_ = false, err_closed_ = false, reaped_ = false;
  int wait_status_ = 0;
  int exit_code_ = -1;
  std::string what_;
  LineSink on_stderr_;
  const std::atomic<bool>* stop_;
};

}  // namespace pgbench
