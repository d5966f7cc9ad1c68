#include "runner/child.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "runner/signals.hpp"

extern char** environ;

namespace pgbench {
namespace {

using Clock = std::chrono::steady_clock;

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// write(2) with SIGPIPE blocked in this thread, a pending one taken back: a child that closed
// its stdin gives EPIPE, never a signal that would end pgbench
ssize_t write_no_sigpipe(int fd, const char* p, std::size_t n) {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  const ssize_t w = ::write(fd, p, n);
  const int e = errno;
  if (w < 0 && e == EPIPE) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  errno = e;
  return w;
}

// reads what `fd` has into `buf`; false at end of file (or an error other than "nothing yet")
bool read_available(int fd, std::string& buf) {
  char chunk[65536];
  while (true) {
    const ssize_t r = ::read(fd, chunk, sizeof chunk);
    if (r > 0) {
      buf.append(chunk, static_cast<std::size_t>(r));
      if (buf.size() > Child::kMaxLine + sizeof chunk) return true;  // the caller refuses it
      continue;
    }
    if (r == 0) return false;
    if (errno == EINTR) continue;
    return errno == EAGAIN || errno == EWOULDBLOCK;
  }
}

std::string seconds_text(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", s);
  return b;
}

}  // namespace

Child::Child(const std::string& command, const std::string& folder, LineSink on_stderr, const std::atomic<bool>* stop)
    : on_stderr_(std::move(on_stderr)), stop_(stop) {
  // what a child starts and leaves behind becomes pgbench's own child when the child dies, so
  // that terminate() reaps it too instead of leaving it to PID 1 (which may not reap at all)
  static std::once_flag subreaper;
  std::call_once(subreaper, [] { prctl(PR_SET_CHILD_SUBREAPER, 1); });
  int in[2] = {-1, -1}, out[2] = {-1, -1}, err[2] = {-1, -1};
  if (pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0) {
    what_ = std::string("could not start the command: no pipes (") + std::strerror(errno) + ")";
    for (int* p : {in, out, err}) {
      close_fd(p[0]);
      close_fd(p[1]);
    }
    return;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err[1], STDERR_FILENO);
  if (!folder.empty()) posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  // a process group of its own (ended as one), default signal dispositions and no blocked ones
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults, none;
  sigemptyset(&defaults);
  for (int s : {SIGINT, SIGTERM, SIGPIPE, SIGHUP, SIGQUIT}) sigaddset(&defaults, s);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  std::string sh = "sh", dash_c = "-c", cmd = command;
  char* argv[] = {sh.data(), dash_c.data(), cmd.data(), nullptr};
  const int rc = posix_spawn(&pid_, "/bin/sh", &actions, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  close_fd(in[0]);
  close_fd(out[1]);
  close_fd(err[1]);
  if (rc != 0) {
    pid_ = -1;
    what_ = std::string("could not start /bin/sh: ") + std::strerror(rc);
    close_fd(in[1]);
    close_fd(out[0]);
    close_fd(err[0]);
    return;
  }
  register_child_group(pid_);  // a quit at once (a second signal) ends the group too
  in_ = in[1];
  out_ = out[0];
  err_ = err[0];
  for (int fd : {in_, out_, err_}) fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
}

Child::~Child() { terminate(); }

void Child::drain_stderr(bool flush_partial) {
  std::size_t start = 0;
  for (std::size_t nl; (nl = err_buf_.find('\n', start)) != std::string::npos; start = nl + 1)
    if (on_stderr_) on_stderr_(err_buf_.substr(start, nl - start));
  err_buf_.erase(0, start);
  // a line without end is handed on in pieces rather than held without bound
  if ((flush_partial && !err_buf_.empty()) || err_buf_.size() > 65536) {
    if (on_stderr_) on_stderr_(err_buf_);
    err_buf_.clear();
  }
}

void Child::note_exit() {
  // the child closed its stdout: how it ended, when it did (peeked at, not reaped, so that its
  // process group stays its own until terminate() ends it)
  for (int i = 0; i < 50; ++i) {
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid_) {
      if (info.si_code == CLD_EXITED) {
        exit_code_ = info.si_status;
        what_ = "exited with status " + std::to_string(info.si_status);
      } else {
        what_ = "killed by signal " + std::to_string(info.si_status);
      }
      break;
    }
    ::usleep(10000);
    what_ = "closed its stdout";
  }
  if (!out_buf_.empty())
    what_ += " after half a line (" + std::to_string(out_buf_.size()) + " bytes without a newline)";
}

Child::Status Child::pump(double timeout_s, const std::function<bool()>& done) {
  if (pid_ < 0) return Status::kNotStarted;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(std::max(0.0, timeout_s)));
  while (true) {
    if (done()) return Status::kOk;
    if (out_buf_.size() > kMaxLine) {
      what_ = "wrote a line longer than " + std::to_string(kMaxLine >> 20) + " MiB";
      return Status::kLineTooLong;
    }
    if (stop_ && stop_->load()) {
      what_ = "stopped by a signal to pgbench";
      return Status::kStopped;
    }
    if (out_closed_) {
      if (!err_closed_) {  // what it said last
        read_available(err_, err_buf_);
      }
      drain_stderr(true);
      note_exit();
      return Status::kExited;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      what_ = "no reply within " + seconds_text(timeout_s) + " s";
      return Status::kTimeout;
    }
    pollfd fds[3];
    nfds_t n = 0;
    fds[n++] = {out_, POLLIN, 0};
    const bool watch_err = !err_closed_, watch_in = in_ >= 0 && !pending_.empty();
    if (watch_err) fds[n++] = {err_, POLLIN, 0};
    if (watch_in) fds[n++] = {in_, POLLOUT, 0};
    // slices of at most 100 ms, so that a stop request is seen promptly
    const int r = ::poll(fds, n, static_cast<int>(std::min<long long>(left, 100)));
    if (r < 0 && errno != EINTR) {
      what_ = std::string("poll failed: ") + std::strerror(errno);
      return Status::kExited;
    }
    if (r <= 0) continue;
    if (fds[0].revents != 0 && !read_available(out_, out_buf_)) out_closed_ = true;
    if (watch_err && fds[1].revents != 0) {
      if (!read_available(err_, err_buf_)) err_closed_ = true;
      drain_stderr(err_closed_);
    }
    if (watch_in && fds[n - 1].revents != 0) {
      const ssize_t w = write_no_sigpipe(in_, pending_.data(), pending_.size());
      if (w > 0) {
        pending_.erase(0, static_cast<std::size_t>(w));
      } else if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        close_fd(in_);  // it closed its stdin: what it does next tells (usually it exits)
        pending_.clear();
        note_exit();  // how it ended, when it did within the grace period
        if (exit_code_ < 0 && what_.rfind("killed", 0) != 0) what_ = "closed its stdin";
        return Status::kExited;
      }
    }
  }
}

Child::Status Child::send(const std::string& line, double timeout_s) {
  if (pid_ < 0) return Status::kNotStarted;
  if (in_ < 0) {
    what_ = "closed its stdin";
    return Status::kExited;
  }
  pending_ += line;
  pending_ += '\n';
  return pump(timeout_s, [this] { return pending_.empty(); });
}

Child::Status Child::receive(std::string& line, double timeout_s) {
  const Status s = pump(timeout_s, [this] { return out_buf_.find('\n') != std::string::npos; });
  if (s != Status::kOk) return s;
  const std::size_t nl = out_buf_.find('\n');
  if (nl > kMaxLine) {
    what_ = "wrote a line longer than " + std::to_string(kMaxLine >> 20) + " MiB";
    return Status::kLineTooLong;
  }
  line = out_buf_.substr(0, nl);
  out_buf_.erase(0, nl + 1);
  return Status::kOk;
}

Child::Status Child::finish(double timeout_s) {
  if (pid_ < 0) return Status::kNotStarted;
  close_fd(in_);
  pending_.clear();
  // whatever it still writes is not a reply: dropped, so that only its exit counts
  return pump(timeout_s, [this] {
    out_buf_.clear();
    return false;
  });
}

void Child::terminate() {
  if (pid_ >= 0 && !reaped_) {
    // end of its input: a well-behaved client exits by itself; one that does not gets SIGTERM.
    // Each grace period watches without reaping, so that the group stays its own.
    close_fd(in_);
    const auto exited_within = [this](int ms) {
      for (int i = 0; i < ms / 10; ++i) {
        siginfo_t info{};
        if (waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid_)
          return true;
        ::usleep(10000);
      }
      return false;
    };
    if (!exited_within(200)) {
      ::kill(-pid_, SIGTERM);
      exited_within(300);
    }
    // whatever is left of the group (the child, or what it started), then the child itself
    ::kill(-pid_, SIGKILL);
    unregister_child_group(pid_);  // before the reaping frees the ID for reuse
    while (::waitpid(pid_, &wait_status_, 0) < 0 && errno == EINTR) {
    }
    reaped_ = true;
    // and the rest of its group, reparented to pgbench (the subreaper) as they die
    for (int i = 0; i < 1000 && ::kill(-pid_, 0) == 0; ++i) {
      while (::waitpid(-pid_, nullptr, WNOHANG) > 0) {
      }
      ::usleep(1000);
    }
    if (err_ >= 0 && !err_closed_) {
      read_available(err_, err_buf_);
      drain_stderr(true);
    }
  }
  close_fd(in_);
  close_fd(out_);
  close_fd(err_);
}

}  // namespace pgbench
