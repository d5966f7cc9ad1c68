#include "io/output.hpp"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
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
}

void write_output(const std::string& path, const std::string& content) {
  if (path == "-") {
    std::cout << content;
    std::cout.flush();
    if (!std::cout) throw OutputError("cannot write to stdout");
    return;
  }
  check_writable(path);
  std::error_code ec;
  const auto st = std::filesystem::symlink_status(path, ec);
  if (!ec && std::filesystem::is_symlink(st)) {
    // write through the link: replace its target, not the link
    const auto target = std::filesystem::weakly_canonical(path, ec);
    if (!ec) return write_output(target.string(), content);
  }
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    // a device or a pipe (e.g. /dev/null): write to it directly, never rename over it
    std::ofstream out(path, std::ios::binary);
    out << content;
    out.flush();
    if (!out) throw OutputError("cannot write " + path);
    return;
  }
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError("cannot write " + tmp);
    out << content;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw OutputError("cannot write " + tmp);
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw OutputError("cannot write " + path + ": " + ec.message());
  }
}

std::string format_double(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::string dump_json(const Json& j) { return j.dump(2) + "\n"; }

Json finite_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace pgbench
