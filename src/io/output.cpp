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

enum class StagedOutputs::Target { kStdout, kDevice, kRegular };

struct StagedOutputs::Out {
  std::string given;  // the path as given, for messages
  std::string path;   // where the content goes (a symlink's target)
  Target target = Target::kRegular;
  std::string tmp;     // kRegular: the temporary file being written
  int fd = -1;         // kRegular: open on tmp from its first piece until it is complete
  std::string buffer;  // what is not written yet (all of it for stdout and devices)
  bool complete = false;
};

namespace {
// a regular file is written in pieces of this: small enough that a buffer does not grow with a
// result file (1 MiB held 2 MB at 40 repeats), large enough that the writes cost nothing
constexpr std::size_t kFlushBytes = std::size_t{1} << 16;

// Writes all of [p, p + n) to fd; false on any failure (errno says why).
bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}
}  // namespace

StagedOutputs::StagedOutputs() = default;

StagedOutputs::~StagedOutputs() {
  for (auto& o : outs_) {
    if (o.fd >= 0) ::close(o.fd);
    if (!committed_ && !o.tmp.empty()) std::remove(o.tmp.c_str());
  }
}

std::size_t StagedOutputs::add(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  Out o;
  o.given = path;
  if (path == "-") {
    o.target = Target::kStdout;
    outs_.push_back(std::move(o));
    return outs_.size() - 1;
  }
  check_writable(path);
  std::error_code ec;
  o.path = path;
  const auto st = std::filesystem::symlink_status(path, ec);
  if (!ec && std::filesystem::is_symlink(st)) {
    // write through the link: replace its target, not the link
    const auto t = std::filesystem::weakly_canonical(path, ec);
    if (!ec) o.path = t.string();
  }
  const auto target_status = std::filesystem::status(o.path, ec);
  if (!ec && std::filesystem::exists(target_status) && !std::filesystem::is_regular_file(target_status)) {
    // a device or a pipe (e.g. /dev/null): written directly at commit(), never renamed over
    o.target = Target::kDevice;
    outs_.push_back(std::move(o));
    return outs_.size() - 1;
  }
  o.tmp = o.path + ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
  outs_.push_back(std::move(o));
  return outs_.size() - 1;
}

void StagedOutputs::write_out(Out& o, std::string_view text) {
  if (o.fd < 0) {  // opened at its first piece, so that only the outputs being written hold one
    o.fd = ::open(o.tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (o.fd < 0) throw OutputError("cannot write " + o.given + ": " + std::strerror(errno));
  }
  if (!write_all(o.fd, text.data(), text.size()))
    throw OutputError("cannot write " + o.given + ": " + std::strerror(errno));
}

void StagedOutputs::flush(Out& o) {
  if (o.target != Target::kRegular) return;
  write_out(o, o.buffer);
  o.buffer.clear();
}

void StagedOutputs::append(std::size_t i, std::string_view text) {
  Out& o = outs_.at(i);
  if (o.complete) throw OutputError("internal: " + o.given + " was written to after it was complete");
  if (o.target == Target::kRegular && o.buffer.empty() && text.size() >= kFlushBytes) {
    write_out(o, text);  // a large piece goes as it is, without a copy
    return;
  }
  o.buffer.append(text);
  if (o.target == Target::kRegular && o.buffer.size() >= kFlushBytes) flush(o);
}

void StagedOutputs::complete(std::size_t i) {
  Out& o = outs_.at(i);
  if (o.complete) return;
  o.complete = true;
  if (o.target != Target::kRegular) return;
  flush(o);
  std::string().swap(o.buffer);  // its memory too: a sweep has as many outputs as experiments
  const bool synced = ::fsync(o.fd) == 0;
  const int err = errno;
  const bool closed = ::close(o.fd) == 0;
  o.fd = -1;
  if (!synced || !closed) throw OutputError("cannot write " + o.given + ": " + std::strerror(synced ? errno : err));
}

void StagedOutputs::commit() {
  // every temporary complete and on disk first
  for (std::size_t i = 0; i < outs_.size(); ++i) complete(i);
  // then stdout and devices, then the renames
  for (auto& o : outs_) {
    if (o.target == Target::kStdout) {
      std::cout << o.buffer;
      std::cout.flush();
      if (!std::cout) throw OutputError("cannot write to stdout");
    } else if (o.target == Target::kDevice) {
      std::ofstream out(o.path, std::ios::binary);
      out << o.buffer;
      out.flush();
      if (!out) throw OutputError("cannot write " + o.path + (errno ? std::string(": ") + std::strerror(errno) : ""));
    }
  }
  for (std::size_t i = 0; i < outs_.size(); ++i) {
    Out& o = outs_[i];
    if (o.target != Target::kRegular) continue;
    std::error_code ec;
    std::filesystem::rename(o.tmp, o.path, ec);
    if (ec) throw OutputError("cannot write " + o.path + ": " + ec.message());  // the rest are removed
    o.tmp.clear();
  }
  committed_ = true;
}

void write_outputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  StagedOutputs staged;
  for (const auto& [path, content] : outputs) staged.append(staged.add(path), content);
  staged.commit();
}

void write_output(const std::string& path, const std::string& content) { write_outputs({{path, content}}); }

}  // namespace pgbench
