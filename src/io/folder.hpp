#pragma once
// The rules of an output folder that pgbench shares with its user's own files
// (docs/usage.md#output-folders):
//   - the folder's manifest, DIR/.pgbench-files.json, lists every file pgbench wrote there with
//     the hash of its content; a file is pgbench's while it is listed and its content matches;
//   - an existing file is overwritten or removed only when it is pgbench's (job files, which
//     shards write at once, are recognised by their own header instead: is_job_file_text);
//   - one writer at a time: DIR/.pgbench.lock, taken with flock, exclusive for commands that
//     write results (sweep, merge, report), shared for shards and single jobs, which write only
//     their own job files; a second writer is refused at once (FolderBusy, exit 75). An exclusive
//     holder removes the lock file when it is done.
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "io/output.hpp"

namespace pgbench {

inline constexpr const char* kFolderManifestName = ".pgbench-files.json";
inline constexpr const char* kFolderManifestFormatV1 = "pgbench-files/1";  // version 1; 2 has the envelope
inline constexpr const char* kFolderLockName = ".pgbench.lock";

class FolderLock {
 public:
  enum class Mode { kShared, kExclusive };
  // Takes DIR's lock without waiting (DIR must exist). FolderBusy names the command and process
  // that hold it when it is held in a mode that excludes `mode`.
  FolderLock(const std::filesystem::path& dir, Mode mode, const std::string& command);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::filesystem::path path_;
  bool exclusive_ = false;
  int fd_ = -1;
};

// The hash a manifest lists for a file (FNV-1a 64 of its content, read in pieces, with no size
// limit), or "" when it is not a regular file or cannot be read.
std::string file_hash(const std::filesystem::path& p);

// The manifest of the files pgbench wrote into one folder, by path relative to it.
class FolderFiles {
 public:
  // Reads DIR's manifest (none: empty). A manifest that cannot be read is refused (ConfigError):
  // without it nothing in the folder can be told to be pgbench's.
  explicit FolderFiles(std::filesystem::path dir);

  const std::filesystem::path& dir() const { return dir_; }
  // Listed, and the file's content still has the listed hash.
  bool ours(const std::string& rel) const;
  // OutputError (exit 73) naming every one of `rels` that exists and is not pgbench's.
  void check_writable(const std::vector<std::string>& rels, const std::string& command) const;
  // Checks them (check_writable), writes them all or none (io/output.hpp's write_outputs), and
  // records them in the manifest.
  void write(const std::vector<std::pair<std::string, std::string>>& files, const std::string& command);
  // Lists files that were just written by another route (the report's figures, which gnuplot
  // writes) with the hash of their content now.
  void record(const std::vector<std::string>& rels);
  // Removes each of `rels` that is pgbench's and forgets it, saving the manifest once; returns
  // how many were removed. Each listed one that exists but changed since pgbench wrote it is
  // left, and named in `changed` (when given); a listed one that is gone is forgotten.
  std::size_t remove_ours(const std::vector<std::string>& rels, std::vector<std::string>* changed = nullptr);
  // The listed files whose path starts with `prefix`.
  std::vector<std::string> listed(const std::string& prefix = "") const;

 private:
  friend class FolderWriter;
  void save();
  std::filesystem::path dir_;
  std::map<std::string, std::string> files_;  // relative path -> content hash
};

// Files written into a folder piece by piece (FolderFiles::write for text too large to hold):
// checked when made (FolderFiles::check_writable), listed in the manifest with their hashes and
// put in place together at commit(), all or none. Destroyed before commit(), it writes nothing.
class FolderWriter {
 public:
  FolderWriter(FolderFiles& folder, std::vector<std::string> rels, const std::string& command);
  // Appends to rels[i]; complete(i) when it has all its text (StagedOutputs::complete).
  void append(std::size_t i, std::string_view text);
  void complete(std::size_t i) { out_.complete(i); }
  void commit();

 private:
  FolderFiles& folder_;
  std::vector<std::string> rels_;
  std::vector<std::uint64_t> hashes_;  // FNV-1a 64 of what each has been given
  StagedOutputs out_;
};

// Whether `text` is (the start of) a job file that pgbench wrote: its first key is
// "format": "pgbench-job/1". A truncated job file still is; a user's file is not.
bool is_job_file_text(const std::string& text);

}  // namespace pgbench
