#pragma once
// The shared body of the file readers' libFuzzer targets (fuzz_result, fuzz_job, fuzz_index,
// fuzz_optimum, fuzz_paper): any input must be read into a typed value or refused with a
// ConfigError (a job file: nullopt with a reason); any other exception, a crash or a sanitizer
// report is a bug. Seeded from the golden files and from files a short run writes
// (scripts/fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.hpp"

#define PGBENCH_FUZZ_READER(body)                                                     \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    const std::string text(reinterpret_cast<const char*>(data), size);                \
    try {                                                                             \
      body;                                                                           \
    } catch (const pgbench::ConfigError&) {                                           \
    }                                                                                 \
    return 0;                                                                         \
  }
