// libFuzzer target: the preset loader. Any input must either load, resolve and validate, or be
// rejected with a ConfigError; any other exception or a crash is a bug. A config that loads
// must survive the round trip through its own JSON echo unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "config/load.hpp"
#include "core/error.hpp"
#include "registry/registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pgbench::Config cfg;
  try {
    pgbench::apply_json(pgbench::parse_json_text(text, "fuzz"), cfg, "fuzz");
    pgbench::resolve(cfg);
    pgbench::validate(cfg);
  } catch (const pgbench::ConfigError&) {
    return 0;  // rejected with a message: fine
  }
  // the echo of a valid config loads back to the same config
  const pgbench::Json echo = pgbench::to_json(cfg);
  pgbench::Config again;
  pgbench::apply_json(echo, again, "echo");
  pgbench::resolve(again);
  pgbench::validate(again);
  if (pgbench::to_json(again) != echo) std::abort();
  return 0;
}
