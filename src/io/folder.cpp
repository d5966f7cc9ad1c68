#include "io/folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "config/load.hpp"
#include "core/error.hpp"
#include "core/input.hpp"
#include "io/checked_json.hpp"
#include "io/envelope.hpp"
#include "io/jobfile.hpp"
#include "io/output.hpp"

namespace pgbench {
namespace fs = std::filesystem;

FolderLock::FolderLock(const fs::path& dir, Mode mode, const std::string& command)
    : path_(dir / kFolderLockName), exclusive_(mode == Mode::kExclusive) {
  for (;;) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputError("cannot create the lock " + path_.string() + ": " + std::strerror(errno));
    if (::flock(fd_, (exclusive_ ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0) {
      const int err = errno;
      std::string holder;
      char buf[512];
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      if (n > 0) holder.assign(buf, static_cast<std::size_t>(n));
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
      ::close(fd_);
      fd_ = -1;
      if (err != EWOULDBLOCK) throw OutputError("cannot lock " + path_.string() + ": " + std::strerror(err));
      throw FolderBusy(command + ": " + dir.string() + " is being written by another pgbench (" +
                       (holder.empty() ? std::string("process unknown") : holder) +
                       "); wait for it to finish, or choose another folder");
    }
    // an exclusive holder removes the file when it is done: the lock is ours only if the path
    // still names the file we locked
    struct stat mine {
    }, now{};
    if (::fstat(fd_, &mine) == 0 && ::stat(path_.c_str(), &now) == 0 && mine.st_ino == now.st_ino &&
        mine.st_dev == now.st_dev)
      break;
    ::close(fd_);
    fd_ = -1;
  }
  // who holds it, for the message of the next writer refused
  const std::string me = "pgbench " + command + ", pid " + std::to_string(::getpid());
  if (exclusive_ || ::lseek(fd_, 0, SEEK_END) == 0) {
    if (::ftruncate(fd_, 0) == 0) {
      const ssize_t w = ::pwrite(fd_, me.data(), me.size(), 0);
      (void)w;
    }
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  // the only holder leaves nothing behind; shared holders leave the file to the others
  if (exclusive_) ::unlink(path_.c_str());
  ::flock(fd_, LOCK_UN);
  ::close(fd_);
}

// the hash of a file's content, or "" when it cannot be read (or is not a regular file). Read in
// pieces, without the size limit of an input: a file pgbench wrote may be larger than any file
// it reads back (a tuning's curves.csv passes 256 MiB), and it must still be known as its own.
std::string file_hash(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return "";
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  std::uint64_t h = kFnv1a64Offset;
  std::string buf(std::size_t{1} << 20, '\0');
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h = fnv1a64(std::string_view(buf.data(), static_cast<std::size_t>(in.gcount())), h);
  }
  if (in.bad()) return "";
  return hex64(h);
}

FolderFiles::FolderFiles(fs::path dir) : dir_(std::move(dir)) {
  const fs::path p = dir_ / kFolderManifestName;
  std::error_code ec;
  if (!fs::exists(p, ec)) return;
  const Json j = parse_json_text(read_input_file(p.string()), p.string());
  const std::string source = p.string();
  const JsonIn root(j, source);
  if (read_envelope(root, FileKind::kFileManifest, {{kFolderManifestFormatV1, 1}}) == 0)
    root.fail("not a list of the files pgbench wrote (no kind \"file-manifest\")");
  root.object({"kind", "schema_version", "format", "files"});
  const JsonIn files = root.at("files");
  if (!files.json().is_object()) files.fail("expected an object of file names and hashes");
  for (auto it = files.json().begin(); it != files.json().end(); ++it) {
    const JsonIn v = files.at(it.key());
    const std::string hash = v.string();
    const fs::path rel(it.key());
    bool plain = !it.key().empty() && rel.is_relative();
    for (const auto& part : rel) plain = plain && part != ".." && part != ".";
    if (!plain) v.fail("not a path inside the folder");
    if (hash.size() != 16 || hash.find_first_not_of("0123456789abcdef") != std::string::npos)
      v.fail("expected a hash of 16 hex digits");
    files_[it.key()] = hash;
  }
}

bool FolderFiles::ours(const std::string& rel) const {
  const auto it = files_.find(rel);
  return it != files_.end() && file_hash(dir_ / rel) == it->second;
}

void FolderFiles::check_writable(const std::vector<std::string>& rels, const std::string& command) const {
  std::vector<std::string> foreign;
  for (const auto& r : rels) {
    std::error_code ec;
    if (fs::exists(dir_ / r, ec) && !ours(r)) foreign.push_back(r);
  }
  if (foreign.empty()) return;
  std::string list;
  for (std::size_t i = 0; i < foreign.size() && i < 10; ++i) list += (i ? ", " : "") + foreign[i];
  if (foreign.size() > 10) list += " and " + std::to_string(foreign.size() - 10) + " more";
  throw OutputError(command + ": " + dir_.string() +
                    " holds files that pgbench did not write (or that were changed "
                    "since): " +
                    list + "; pgbench overwrites only files its manifest " + kFolderManifestName +
                    " lists unchanged. Move them, or choose another folder");
}

void FolderFiles::write(const std::vector<std::pair<std::string, std::string>>& files, const std::string& command) {
  std::vector<std::string> rels;
  for (const auto& f : files) rels.push_back(f.first);
  FolderWriter w(*this, rels, command);
  for (std::size_t i = 0; i < files.size(); ++i) w.append(i, files[i].second);
  w.commit();
}

FolderWriter::FolderWriter(FolderFiles& folder, std::vector<std::string> rels, const std::string& command)
    : folder_(folder), rels_(std::move(rels)), hashes_(rels_.size(), kFnv1a64Offset) {
  folder_.check_writable(rels_, command);
  for (const auto& rel : rels_) {
    std::error_code ec;
    fs::create_directories((folder_.dir_ / rel).parent_path(), ec);
    out_.add((folder_.dir_ / rel).string());
  }
}

void FolderWriter::append(std::size_t i, std::string_view text) {
  hashes_.at(i) = fnv1a64(text, hashes_[i]);
  out_.append(i, text);
}

void FolderWriter::commit() {
  // listed before they are put in place, so that a run killed in between finds them listed; if
  // that fails (no file is replaced then), the manifest goes back to what it was
  const auto before = folder_.files_;
  for (std::size_t i = 0; i < rels_.size(); ++i) folder_.files_[rels_[i]] = hex64(hashes_[i]);
  folder_.save();
  try {
    out_.commit();
  } catch (...) {
    folder_.files_ = before;
    try {
      folder_.save();
    } catch (const std::exception&) {
    }
    throw;
  }
}

void FolderFiles::record(const std::vector<std::string>& rels) {
  if (rels.empty()) return;
  for (const auto& rel : rels)
    if (const std::string h = file_hash(dir_ / rel); !h.empty()) files_[rel] = h;
  save();
}

std::size_t FolderFiles::remove_ours(const std::vector<std::string>& rels, std::vector<std::string>* changed) {
  std::size_t removed = 0;
  bool forgot = false;
  std::error_code ec;
  for (const auto& rel : rels) {
    if (!ours(rel)) {
      if (!files_.count(rel)) continue;
      if (!fs::exists(dir_ / rel, ec)) {  // listed, and gone: forgotten
        files_.erase(rel);
        forgot = true;
      } else if (changed) {
        changed->push_back(rel);
      }
      continue;
    }
    if (fs::remove(dir_ / rel, ec)) ++removed;
    files_.erase(rel);
    forgot = true;
  }
  // one save for all: a run stopped before it leaves listed files that are gone, which ours()
  // tells apart (no content to match) and the next call forgets
  if (forgot) save();
  return removed;
}

std::vector<std::string> FolderFiles::listed(const std::string& prefix) const {
  std::vector<std::string> out;
  for (const auto& [rel, hash] : files_)
    if (rel.rfind(prefix, 0) == 0) out.push_back(rel);
  return out;
}

void FolderFiles::save() {
  Json j = envelope(FileKind::kFileManifest);
  Json files = Json::object();
  for (const auto& [rel, hash] : files_) files[rel] = hash;
  j["files"] = files;
  write_output((dir_ / kFolderManifestName).string(), dump_json(j));
}

bool is_job_file_text(const std::string& text) {
  std::string squeezed;
  for (char ch : text) {
    if (ch != ' ' && ch != '\n' && ch != '\r' && ch != '\t') squeezed += ch;
    if (squeezed.size() >= 40) break;
  }
  return squeezed.rfind(std::string("{\"format\":\"") + kJobFormatV1 + "\"", 0) == 0 ||
         squeezed.rfind(std::string("{\"kind\":\"") + schema_of(FileKind::kJobFile).kind + "\"", 0) == 0;
}

}  // namespace pgbench
