#include "io/output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "core/error.hpp"

namespace pgbench {

void check_writable(const std::string& path) {
  if (path.empty() || path == "-") return;
  const std::filesystem::path p(path);
  const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw OutputError("cannot write " + path + ": no such directory " + dir.string());
  if (std::filesystem::is_directory(p, ec)) throw OutputError("cannot write " + path + ": it is a directory");
  if (access(dir.c_str(), W_OK) != 0) throw OutputError("cannot write " + path + ": directory not writable");
  // a device or pipe is written as it is; a regular file through a temporary beside it: make
  // (and remove) one now, so that a file system that refuses it (/proc, a name too long, no
  // space for an inode) fails before the work, not after
  if (std::filesystem::exists(p, ec) && !std::filesystem::is_regular_file(p, ec)) {
    // a device is written as it is, so whether it takes the data shows only then; Linux's full
    // device (1, 7), the usual stand-in for a full disk, refuses every write: say so now
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode) && major(st.st_rdev) == 1 && minor(st.st_rdev) == 7)
      throw OutputError("cannot write " + path + ": No space left on device (the full device refuses every write)");
    return;
  }
  const std::string probe = path + ".tmp." + std::to_string(::getpid()) + ".999999";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError("cannot write " + path + ": " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

namespace {

enum class Target { kStdout, kDevice, kRegular };

struct Staged {
  std::string path;  // where the content goes (a symlink's target)
  Target target = Target::kRegular;
  std::string tmp;  // kRegular: the written temporary file
  const std::string* content = nullptr;
};

// Writes all of `content` to a new file and flushes it to disk; false on any failure.
bool write_new_file(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  const char* p = content.data();
  std::size_t left = content.size();
  bool ok = true;
  while (ok && left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) {
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  ok = ok && ::fsync(fd) == 0;
  ok = (::close(fd) == 0) && ok;
  return ok;
}

Staged stage(const std::string& path, const std::string& content) {
  static std::atomic<unsigned> counter{0};
  Staged s;
  s.content = &content;
  if (path == "-") {
    s.target = Target::kStdout;
    return s;
  }
  check_writable(path);
  std::error_code ec;
  s.path = path;
  const auto st = std::filesystem::symlink_status(path, ec);
  if (!ec && std::filesystem::is_symlink(st)) {
    // write through the link: replace its target, not the link
    const auto t = std::filesystem::weakly_canonical(path, ec);
    if (!ec) s.path = t.string();
  }
  const auto target_status = std::filesystem::status(s.path, ec);
  if (!ec && std::filesystem::exists(target_status) && !std::filesystem::is_regular_file(target_status)) {
    // a device or a pipe (e.g. /dev/null): written directly, never renamed over
    s.target = Target::kDevice;
    return s;
  }
  s.tmp = s.path + ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
  if (!write_new_file(s.tmp, content)) {
    const int err = errno;
    std::remove(s.tmp.c_str());
    throw OutputError("cannot write " + path + ": " + std::strerror(err));
  }
  return s;
}

void write_direct(const Staged& s) {
  if (s.target == Target::kStdout) {
    std::cout << *s.content;
    std::cout.flush();
    if (!std::cout) throw OutputError("cannot write to stdout");
    return;
  }
  std::ofstream out(s.path, std::ios::binary);
  out << *s.content;
  out.flush();
  if (!out) throw OutputError("cannot write " + s.path + (errno ? std::string(": ") + std::strerror(errno) : ""));
}

void remove_temporaries(const std::vector<Staged>& staged) {
  for (const auto& s : staged)
    if (!s.tmp.empty()) std::remove(s.tmp.c_str());
}

}  // namespace

void write_outputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<Staged> staged;
  staged.reserve(outputs.size());
  try {
    for (const auto& [path, content] : outputs) staged.push_back(stage(path, content));
    for (const auto& s : staged)
      if (s.target != Target::kRegular) write_direct(s);
  } catch (...) {
    remove_temporaries(staged);
    throw;
  }
  for (std::size_t i = 0; i < staged.size(); ++i) {
    if (staged[i].target != Target::kRegular) continue;
    std::error_code ec;
    std::filesystem::rename(staged[i].tmp, staged[i].path, ec);
    if (ec) {
      remove_temporaries({staged.begin() + static_cast<std::ptrdiff_t>(i), staged.end()});
      throw OutputError("cannot write " + staged[i].path + ": " + ec.message());
    }
  }
}

void write_output(const std::string& path, const std::string& content) { write_outputs({{path, content}}); }

}  // namespace pgbench
