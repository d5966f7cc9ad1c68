cmake_minimum_required(VERSION 3.25)
project(pgbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PGBENCH_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(PGBENCH_BUILD_TESTS "Build the Catch2 test suite" ON)
option(BUILD_TESTING "Build the tests (CMake's convention; OFF builds without Catch2)" ON)
option(PGBENCH_FUZZ "Build the libFuzzer targets of the config loader (needs clang)" OFF)
set(PGBENCH_SANITIZE "" CACHE STRING "Sanitizers: '', 'address;undefined' or 'thread'")

# Every dependency comes from a Debian 12 package; name the package when one is missing.
macro(pgbench_require pkg apt)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "pgbench needs ${pkg}: install it with `apt-get install ${apt}` "
                        "(or run scripts/install-deps.sh)")
  endif()
endmacro()
pgbench_require(Eigen3 libeigen3-dev 3.3 NO_MODULE)
pgbench_require(CLI11 libcli11-dev)
pgbench_require(nlohmann_json nlohmann-json3-dev 3.10)
pgbench_require(spdlog libspdlog-dev)
find_package(Threads REQUIRED)

set(PGBENCH_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
                     -Wnon-virtual-dtor -Wold-style-cast)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND PGBENCH_WARNINGS -Wno-restrict)  # GCC 12 false positive in std::string (GCC bug 105651)
endif()
if(PGBENCH_WERROR)
  list(APPEND PGBENCH_WARNINGS -Werror)
endif()
# No automatic contraction of a*b+c into FMA: GCC contracts by default in C++, which would make
# the AVX2/AVX-512 clones of the plant kernel round differently from the portable one, and
# results depend on the machine's instruction set. Fused multiply-adds happen only where the
# source writes std::fma, which rounds once on every machine (src/core/simd.hpp).
add_compile_options(-ffp-contract=off)
if(PGBENCH_SANITIZE)
  string(REPLACE ";" "," _san "${PGBENCH_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_san})
endif()
if(PGBENCH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage feedback from the whole core
endif()

# Build provenance for the result files' `context` block. The commit is taken at every build
# (cmake/git_commit.cmake), not when CMake configures, so that it names the code that was built.
configure_file(src/core/build_info.hpp.in ${CMAKE_BINARY_DIR}/generated/pgbench/build_info.hpp)
# The paper's numbers, compiled into the report (CMake reconfigures when the file changes).
file(READ docs/paper-numbers.json PGBENCH_PAPER_NUMBERS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS docs/paper-numbers.json)
configure_file(src/report/paper_numbers.hpp.in ${CMAKE_BINARY_DIR}/generated/pgbench/paper_numbers.hpp @ONLY)
add_custom_target(pgbench_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                          -DOUT=${CMAKE_BINARY_DIR}/generated/pgbench/git_commit.hpp -P
                          ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/pgbench/git_commit.hpp
                  COMMENT "git commit for the build stamp" VERBATIM)

# Two libraries along the layer order (docs/extending.md#layers): the model (core .. registry:
# plants, methods, the config and its loader) and the application on top of it (experiment ..
# cli). The fuzz targets need only the model, so their sanitizer build compiles half the code.
file(GLOB PGBENCH_MODEL_SOURCES CONFIGURE_DEPENDS
     src/core/*.cpp src/runner/*.cpp src/stats/*.cpp src/config/*.cpp src/plant/*.cpp src/policy/*.cpp
     src/rollout/*.cpp src/estimators/*.cpp src/updaters/*.cpp src/methods/*.cpp src/registry/*.cpp)
file(GLOB PGBENCH_CORE_SOURCES CONFIGURE_DEPENDS
     src/experiment/*.cpp src/io/*.cpp src/sweep/*.cpp src/report/*.cpp src/compare/*.cpp src/cli/*.cpp)
add_library(pgbench_model STATIC ${PGBENCH_MODEL_SOURCES})
target_include_directories(pgbench_model PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_compile_options(pgbench_model PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench_model PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(pgbench_model PUBLIC PGBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_library(pgbench_core STATIC ${PGBENCH_CORE_SOURCES})
add_dependencies(pgbench_core pgbench_git_commit)
target_compile_options(pgbench_core PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench_core PUBLIC pgbench_model CLI11::CLI11 spdlog::spdlog)

add_executable(pgbench src/main.cpp)
target_compile_options(pgbench PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench PRIVATE pgbench_core)

add_executable(pgbench_bench bench/bench_main.cpp)
target_compile_options(pgbench_bench PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench_bench PRIVATE pgbench_core)

if(PGBENCH_BUILD_TESTS AND BUILD_TESTING)
  pgbench_require(Catch2 catch2 2.13)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets for the config loader (clang only): cmake --preset fuzz; see docs/cli.md.
if(PGBENCH_FUZZ)
  foreach(target fuzz_preset fuzz_set)
    add_executable(${target} fuzz/${target}.cpp)
    target_compile_options(${target} PRIVATE ${PGBENCH_WARNINGS} -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${target} PRIVATE pgbench_model)
  endforeach()
endif()
