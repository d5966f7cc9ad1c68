#pragma once
// Writing result files: atomically (a temporary file in the same folder, then rename), or to
// stdout for "-". Numbers are printed in their shortest exact (round-trip) form (core/json.hpp).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/json.hpp"

namespace pgbench {

// Writes `content` to `path` ("-" is stdout). Throws OutputError.
void write_output(const std::string& path, const std::string& content);
// Writes several outputs as one: every regular file goes to a temporary file first, devices
// and pipes are written next, and only then are the temporary files renamed into place. If
// any write fails, no regular file is replaced. Throws OutputError.
void write_outputs(const std::vector<std::pair<std::string, std::string>>& outputs);

// The same, for outputs written piece by piece, so that none has to be held whole in memory
// (a sweep's curves.csv.gz): add() each output, append() its text in as many pieces as it
// takes, then commit() puts them all in place. A regular file is written to its temporary as it
// comes (in pieces of 1 MiB; the temporary is opened at the first); stdout and devices get their
// text at commit(), after every temporary is complete. Destroyed before commit() (or when
// commit() throws), it removes its temporaries and replaces nothing. Every call throws
// OutputError.
class StagedOutputs {
 public:
  StagedOutputs();
  ~StagedOutputs();
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  // Stages `path` ("-" is stdout) and returns its index for append().
  std::size_t add(const std::string& path);
  void append(std::size_t i, std::string_view text);
  // Output i has all its text: its temporary is written out, synced and closed (only the
  // outputs still being written hold a file descriptor).
  void complete(std::size_t i);
  void commit();

 private:
  enum class Target;
  struct Out;
  void write_out(Out& o, std::string_view text);
  void flush(Out& o);
  std::vector<Out> outs_;
  bool committed_ = false;
};
// Fails early (OutputError) when `path` cannot be written, before any work is done.
void check_writable(const std::string& path);

}  // namespace pgbench
