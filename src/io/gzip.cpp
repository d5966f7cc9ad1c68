#include "io/gzip.hpp"

#include <zlib.h>

#include <climits>

#include "core/error.hpp"

namespace pgbench {

struct GzipWriter::State {
  z_stream z{};
  bool finished = false;
};

GzipWriter::GzipWriter() : s_(std::make_unique<State>()) {
  // windowBits 15 + 16: a gzip wrapper, whose header zlib writes with no name and time 0
  if (deflateInit2(&s_->z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw OutputError("cannot start zlib's compressor");
}

GzipWriter::~GzipWriter() { deflateEnd(&s_->z); }

namespace {
// Runs deflate over `text` with `flush` until it has taken all of it (and, for Z_FINISH, ended).
std::string deflate_all(z_stream& z, std::string_view text, int flush) {
  std::string out;
  char buf[1 << 16];
  std::size_t offset = 0;
  while (true) {
    // zlib counts in uInt: a longer text goes in slices
    const std::size_t slice = std::min<std::size_t>(text.size() - offset, UINT_MAX / 2);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data() + offset));
    z.avail_in = static_cast<uInt>(slice);
    const bool last = offset + slice == text.size();
    int rc = Z_OK;
    do {
      z.next_out = reinterpret_cast<Bytef*>(buf);
      z.avail_out = sizeof buf;
      rc = deflate(&z, last ? flush : Z_NO_FLUSH);
      if (rc == Z_STREAM_ERROR) throw OutputError("zlib's compressor failed");
      out.append(buf, sizeof buf - z.avail_out);
    } while (z.avail_out == 0 || (last && flush == Z_FINISH && rc != Z_STREAM_END));
    offset += slice;
    if (last) return out;
  }
}
}  // namespace

std::string GzipWriter::write(std::string_view text) {
  if (s_->finished) throw OutputError("internal: a gzip stream written to after its end");
  return deflate_all(s_->z, text, Z_NO_FLUSH);
}

std::string GzipWriter::finish() {
  if (s_->finished) throw OutputError("internal: a gzip stream ended twice");
  s_->finished = true;
  return deflate_all(s_->z, {}, Z_FINISH);
}

bool is_gzip(std::string_view data) {
  return data.size() >= 2 && static_cast<unsigned char>(data[0]) == 0x1f && static_cast<unsigned char>(data[1]) == 0x8b;
}

std::string gunzip(std::string_view data, const std::string& source, std::size_t max_bytes) {
  if (!is_gzip(data)) throw InputError(source + ": not a gzip stream");
  std::string out;
  std::size_t offset = 0;
  char buf[1 << 16];
  while (offset < data.size()) {  // one member after another
    z_stream z{};
    if (inflateInit2(&z, 15 + 16) != Z_OK) throw InputError(source + ": cannot start zlib's decompressor");
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
      const std::size_t slice = std::min<std::size_t>(data.size() - offset, UINT_MAX / 2);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data() + offset));
      z.avail_in = static_cast<uInt>(slice);
      z.next_out = reinterpret_cast<Bytef*>(buf);
      z.avail_out = sizeof buf;
      rc = inflate(&z, Z_NO_FLUSH);
      offset += slice - z.avail_in;
      out.append(buf, sizeof buf - z.avail_out);
      if (out.size() > max_bytes) {
        inflateEnd(&z);
        throw InputError(source + ": more than " + std::to_string(max_bytes) + " bytes once decompressed");
      }
      if (rc == Z_STREAM_END) break;
      const bool stuck = rc == Z_BUF_ERROR && z.avail_out != 0;
      if ((rc != Z_OK && rc != Z_BUF_ERROR) || stuck || (offset == data.size() && z.avail_out != 0)) {
        const std::string why = rc == Z_DATA_ERROR ? std::string(" (") + (z.msg ? z.msg : "corrupt data") + ")" : "";
        inflateEnd(&z);
        throw InputError(source + ": a damaged or truncated gzip stream" + why);
      }
    }
    inflateEnd(&z);
  }
  return out;
}

}  // namespace pgbench
