// runner/child: a program spoken to in lines, each fault a status within its timeout, and no
// process left behind (the ground the external methods of issue 27 stand on).
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "runner/child.hpp"

using pgbench::Child;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// true while any process of group `pgid` exists (zombies included)
bool group_alive(pid_t pgid) { return ::kill(-pgid, 0) == 0; }

}  // namespace

TEST_CASE("child: requests and replies are lines, and stderr lines reach the sink", "[child]") {
  std::vector<std::string> err;
  Child c("while read -r l; do echo \"got $l\"; echo \"note $l\" >&2; done", "",
          [&](const std::string& l) { err.push_back(l); });
  REQUIRE(c.pid() > 0);
  for (const std::string msg : {"one", "{\"a\": [1, 2]}", ""}) {
    REQUIRE(c.send(msg, 5) == Child::Status::kOk);
    std::string reply;
    REQUIRE(c.receive(reply, 5) == Child::Status::kOk);
    CHECK(reply == "got " + msg);
  }
  const pid_t pgid = c.pid();
  c.terminate();
  CHECK_FALSE(group_alive(pgid));
  // its stderr, every line of it by the end
  CHECK(err == std::vector<std::string>{"note one", "note {\"a\": [1, 2]}", "note "});
}

TEST_CASE("child: a child that hangs times out within its timeout and is ended with its whole group", "[child]") {
  // a grandchild in the same group: `sleep` started by the shell
  Child c("sleep 100 & sleep 100; wait", "", nullptr);
  const pid_t pgid = c.pid();
  std::string line;
  const auto t0 = Clock::now();
  CHECK(c.receive(line, 0.3) == Child::Status::kTimeout);
  const double waited = seconds_since(t0);
  CHECK(waited >= 0.29);
  CHECK(waited < 2.0);
  CHECK(c.what() == "no reply within 0.3 s");
  CHECK(group_alive(pgid));
  const auto t1 = Clock::now();
  c.terminate();
  CHECK(seconds_since(t1) < 2.0);  // SIGTERM ends sleep; SIGKILL would follow
  CHECK_FALSE(group_alive(pgid));
}

TEST_CASE("child: an exit, half a line, a signal and a command that cannot start are told apart", "[child]") {
  std::string line;
  {
    Child c("exit 3", "", nullptr);
    CHECK(c.receive(line, 5) == Child::Status::kExited);
    CHECK(c.what() == "exited with status 3");
  }
  {
    Child c("printf 'half a'", "", nullptr);
    CHECK(c.receive(line, 5) == Child::Status::kExited);
    CHECK(c.what() == "exited with status 0 after half a line (6 bytes without a newline)");
  }
  {
    Child c("kill -9 $$", "", nullptr);
    CHECK(c.receive(line, 5) == Child::Status::kExited);
    CHECK(c.what() == "killed by signal 9");
  }
  {
    Child c("/nonexistent/method.py", "", nullptr);
    CHECK(c.receive(line, 5) == Child::Status::kExited);
    CHECK(c.what() == "exited with status 127");  // sh's "not found"
  }
  {
    Child c("true", "/nonexistent-folder", nullptr);
    CHECK(c.receive(line, 5) != Child::Status::kOk);
  }
  {
    // a child that stops reading: the request is not taken, and send says so without SIGPIPE
    Child c("exec 0<&-; sleep 5", "", nullptr);
    const std::string big(1 << 20, 'x');
    const auto s = c.send(big, 1);
    CHECK((s == Child::Status::kExited || s == Child::Status::kTimeout));
  }
}

TEST_CASE("child: a stderr flood before the reply, and a slow reply within the timeout, work", "[child]") {
  std::size_t lines = 0, bytes = 0;
  // 4 MiB of stderr before it reads its request: pgbench must drain stderr while it writes
  Child c("head -c 4194304 /dev/zero | tr '\\0' 'e' | fold -w 100 >&2; read -r l; sleep 0.5; echo \"late $l\"", "",
          [&](const std::string& l) {
            ++lines;
            bytes += l.size();
          });
  REQUIRE(c.send("x", 10) == Child::Status::kOk);
  std::string reply;
  REQUIRE(c.receive(reply, 10) == Child::Status::kOk);
  CHECK(reply == "late x");
  c.terminate();  // stderr and stdout are two pipes: the end of stderr is read by the end
  CHECK(bytes == 4194304u);
  CHECK(lines == 41944u);
}

TEST_CASE("child: a line beyond the limit is refused, not buffered without bound", "[child]") {
  Child c("head -c 70000000 /dev/zero | tr '\\0' 'a'; echo", "", nullptr);
  std::string line;
  CHECK(c.receive(line, 20) == Child::Status::kLineTooLong);
  CHECK(c.what() == "wrote a line longer than 64 MiB");
}

TEST_CASE("child: a stop request ends a wait within a fraction of a second", "[child][signals]") {
  std::atomic<bool> stop{false};
  Child c("sleep 100", "", nullptr, &stop);
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  std::string line;
  const auto t0 = Clock::now();
  CHECK(c.receive(line, 60) == Child::Status::kStopped);
  CHECK(seconds_since(t0) < 1.0);
  t.join();
  const pid_t pgid = c.pid();
  c.terminate();
  CHECK_FALSE(group_alive(pgid));
}
