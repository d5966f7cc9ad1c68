#pragma once
// gzip streams (RFC 1952) through zlib, for outputs that are mostly repetition (a sweep's
// curves.csv.gz, which pandas, R and DuckDB read as they are). The stream is deterministic: no
// file name, modification time 0, zlib's default level, so the same text gives the same bytes
// with the same zlib.
#include <memory>
#include <string>
#include <string_view>

namespace pgbench {

class GzipWriter {
 public:
  GzipWriter();  // OutputError when zlib cannot start
  ~GzipWriter();
  GzipWriter(const GzipWriter&) = delete;
  GzipWriter& operator=(const GzipWriter&) = delete;
  // Compresses `text`; returns the compressed bytes that are ready (often none).
  std::string write(std::string_view text);
  // Ends the stream: the last compressed bytes and the trailer (CRC-32, length). Once.
  std::string finish();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// Whether `data` starts like a gzip stream (its two magic bytes).
bool is_gzip(std::string_view data);
// The text of a whole gzip stream (several members are joined, as gunzip does). InputError
// naming `source` when it is not one, is truncated or fails its CRC; never longer than
// `max_bytes` (InputError past it).
std::string gunzip(std::string_view data, const std::string& source, std::size_t max_bytes = std::size_t{1} << 32);

}  // namespace pgbench
