// io/gzip: the writer's stream is one that zlib's own reader and the gzip format's rules accept
// (checked against Python's gzip module in test_sweep.cpp), deterministic, and the reader refuses
// what is not a whole stream.
#include <catch2/catch.hpp>
#include <string>

#include "core/error.hpp"
#include "io/gzip.hpp"

using namespace pgbench;

namespace {
std::string compress(const std::string& text, std::size_t piece) {
  GzipWriter w;
  std::string out;
  for (std::size_t at = 0; at < text.size(); at += piece) out += w.write(std::string_view(text).substr(at, piece));
  return out + w.finish();
}
}  // namespace

TEST_CASE("gzip: a stream written in pieces reads back whole, and the same text gives the same bytes", "[gzip]") {
  std::string text;
  for (int i = 0; i < 200000; ++i) text += "run,fd,gd,0.01," + std::to_string(i % 20) + "," + std::to_string(i) + "\n";
  const std::string a = compress(text, 7), b = compress(text, 1 << 20);
  CHECK(gunzip(a, "a") == text);
  CHECK(a == b);  // the pieces do not change the stream
  CHECK(a.size() < text.size() / 5);
  // RFC 1952's header: magic, deflate, no flags, modification time 0
  REQUIRE(a.size() > 18);
  CHECK(static_cast<unsigned char>(a[0]) == 0x1f);
  CHECK(static_cast<unsigned char>(a[1]) == 0x8b);
  CHECK(a[2] == 8);
  CHECK(a[3] == 0);
  CHECK(a.substr(4, 4) == std::string(4, '\0'));
  // an empty text is a stream too; two streams one after the other read as one text, as gunzip does
  CHECK(gunzip(compress("", 1), "empty").empty());
  CHECK(gunzip(compress("ab", 1) + compress("cd", 1), "two") == "abcd");
}

TEST_CASE("gzip: the reader refuses what is not a gzip stream, a truncated one and one that fails its CRC", "[gzip]") {
  const std::string text(100000, 'x');
  const std::string z = compress(text + "y", 4096);
  CHECK_THROWS_WITH(gunzip("experiment,method\n", "plain.csv"), Catch::Contains("plain.csv: not a gzip stream"));
  CHECK_THROWS_WITH(gunzip(z.substr(0, z.size() - 3), "cut"), Catch::Contains("truncated"));
  CHECK_THROWS_WITH(gunzip(z.substr(0, 30), "cut"), Catch::Contains("truncated"));
  std::string crc = z;
  crc[crc.size() - 6] = static_cast<char>(crc[crc.size() - 6] ^ 1);  // a bit of the CRC-32
  CHECK_THROWS_AS(gunzip(crc, "crc"), InputError);
  CHECK_THROWS_WITH(gunzip(z + "junk", "tail"), Catch::Contains("tail"));
  CHECK_THROWS_WITH(gunzip(z, "big", 1000), Catch::Contains("more than 1000 bytes"));
}
