// libFuzzer target: the --set key=value parser. Each input line is one override, applied in
// order to the defaults; the result must validate or be rejected with a ConfigError. Any other
// exception or a crash is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "config/load.hpp"
#include "core/error.hpp"
#include "registry/registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pgbench::Config cfg;
  try {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) pgbench::apply_set(line, cfg);
    pgbench::resolve(cfg);
    pgbench::validate(cfg);
  } catch (const pgbench::ConfigError&) {
    return 0;
  }
  const pgbench::Json echo = pgbench::to_json(cfg);
  pgbench::Config again;
  pgbench::apply_json(echo, again, "echo");
  pgbench::resolve(again);
  if (pgbench::to_json(again) != echo) std::abort();
  return 0;
}
