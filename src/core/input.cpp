#include "core/input.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace pgbench {

std::string read_input_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (path.empty()) throw InputError("cannot read an input file with an empty name");
  if (ec || !fs::exists(st)) throw InputError("cannot read " + path + ": no such file");
  if (fs::is_directory(st)) throw InputError("cannot read " + path + ": it is a directory");
  if (fs::is_regular_file(st)) {
    const auto size = fs::file_size(path, ec);
    if (!ec && size > kMaxInputBytes)
      throw InputError("cannot read " + path + ": " + std::to_string(size >> 20) + " MiB is more than the " +
                       std::to_string(kMaxInputBytes >> 20) + " MiB an input may have");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError("cannot read " + path + ": read error");
  std::string text = std::move(ss).str();
  if (text.size() > kMaxInputBytes) throw InputError("cannot read " + path + ": too large");
  return text;
}

}  // namespace pgbench
