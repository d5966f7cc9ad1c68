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
option(PGBENCH_PORTABLE_ONLY "Compile only the portable code path, no x86-64-v3/v4 clones (to measure it)" OFF)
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
pgbench_require(ZLIB zlib1g-dev)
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
if(PGBENCH_PORTABLE_ONLY)
  add_compile_definitions(PGBENCH_PORTABLE_ONLY)
endif()
# Eigen fuses a*b+c in its packet math wherever the target predefines __ARM_FEATURE_FMA (every
# arm64), while on x86-64 its SSE2 packets (the baseline Eigen is compiled for) multiply and add
# apart: the linear algebra of the estimators (FD's regression, eNAC's least squares) would round
# differently on arm64. Without the macro its NEON pmadd is a multiply and an add, as on x86-64
# (docs/performance.md#arm64).
# Its matrix-product kernel fuses with two NEON intrinsics of its own, which
# src/core/eigen_arm64.hpp redefines as a multiply and an add for every file.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  add_compile_options(-U__ARM_FEATURE_FMA -include ${CMAKE_SOURCE_DIR}/src/core/eigen_arm64.hpp)
endif()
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

# Three libraries along the layer order (docs/extending.md#layers): the model (core .. registry:
# plants, methods, the config and its loader), the runs and their files (experiment, io: the
# result, job, index, optimum and paper readers) and the application on top (sweep .. cli). The
# fuzz targets need only the first two, so their sanitizer build compiles about half the code.
file(GLOB PGBENCH_MODEL_SOURCES CONFIGURE_DEPENDS
     src/core/*.cpp src/runner/*.cpp src/stats/*.cpp src/config/*.cpp src/plant/*.cpp src/policy/*.cpp
     src/rollout/*.cpp src/estimators/*.cpp src/updaters/*.cpp src/methods/*.cpp src/registry/*.cpp)
file(GLOB PGBENCH_IO_SOURCES CONFIGURE_DEPENDS src/experiment/*.cpp src/io/*.cpp)
file(GLOB PGBENCH_CORE_SOURCES CONFIGURE_DEPENDS
     src/sweep/*.cpp src/report/*.cpp src/compare/*.cpp src/cli/*.cpp)
add_library(pgbench_model STATIC ${PGBENCH_MODEL_SOURCES})
target_include_directories(pgbench_model PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_compile_options(pgbench_model PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench_model PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(pgbench_model PUBLIC PGBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_library(pgbench_io STATIC ${PGBENCH_IO_SOURCES})
add_dependencies(pgbench_io pgbench_git_commit)
target_compile_options(pgbench_io PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench_io PUBLIC pgbench_model ZLIB::ZLIB)
add_library(pgbench_core STATIC ${PGBENCH_CORE_SOURCES})
add_dependencies(pgbench_core pgbench_git_commit)
target_compile_options(pgbench_core PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench_core PUBLIC pgbench_io CLI11::CLI11 spdlog::spdlog)

add_executable(pgbench src/main.cpp)
target_compile_options(pgbench PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench PRIVATE pgbench_core)

add_executable(pgbench_bench bench/bench_main.cpp)
target_compile_options(pgbench_bench PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench_bench PRIVATE pgbench_core)

# ---- install and package (docs/install.md) --------------------------------------------------
# `cmake --install build [--prefix P]`: P/bin/pgbench, man pages pgbench(1) and pgbench-CMD(1)
# made by help2man from the built binary's help, the bash, zsh and fish completions made by
# `pgbench completion SHELL`, and the docs in P/share/doc/pgbench. Both are generated at build
# time from the binary itself (target pgbench_extras, part of `all`), so they cannot fall behind
# its command line. A build of the pgbench target alone installs without them, and says so.
include(GNUInstallDirs)
install(TARGETS pgbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(PGBENCH_GEN ${CMAKE_BINARY_DIR}/share)
# each shell's file and where that shell looks for it
set(PGBENCH_COMPLETIONS "bash|bash-completion/completions|pgbench" "zsh|zsh/site-functions|_pgbench"
                        "fish|fish/vendor_completions.d|pgbench.fish")
set(PGBENCH_DOC_OUTPUTS)
foreach(entry IN LISTS PGBENCH_COMPLETIONS)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 shell)
  list(GET parts 1 dir)
  list(GET parts 2 name)
  add_custom_command(OUTPUT ${PGBENCH_GEN}/${dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${PGBENCH_GEN}/${dir}
                     COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:pgbench> -DSHELL=${shell}
                             -DOUT=${PGBENCH_GEN}/${dir}/${name} -P ${CMAKE_SOURCE_DIR}/cmake/completion.cmake
                     DEPENDS pgbench ${CMAKE_SOURCE_DIR}/cmake/completion.cmake
                     COMMENT "${shell} completion from pgbench completion ${shell}" VERBATIM)
  list(APPEND PGBENCH_DOC_OUTPUTS ${PGBENCH_GEN}/${dir}/${name})
  install(FILES ${PGBENCH_GEN}/${dir}/${name} DESTINATION ${CMAKE_INSTALL_DATADIR}/${dir} OPTIONAL)
endforeach()
find_program(PGBENCH_HELP2MAN help2man)
if(PGBENCH_HELP2MAN)
  add_custom_command(OUTPUT ${PGBENCH_GEN}/man1/pgbench.1.gz
                     COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${PGBENCH_HELP2MAN} -DEXE=$<TARGET_FILE:pgbench>
                             -DVERSION=${PROJECT_VERSION} -DDIR=${PGBENCH_GEN}/man1 -P
                             ${CMAKE_SOURCE_DIR}/cmake/man_pages.cmake
                     DEPENDS pgbench ${CMAKE_SOURCE_DIR}/cmake/man_pages.cmake
                     COMMENT "man pages from pgbench --help by help2man" VERBATIM)
  list(APPEND PGBENCH_DOC_OUTPUTS ${PGBENCH_GEN}/man1/pgbench.1.gz)
  install(DIRECTORY ${PGBENCH_GEN}/man1 DESTINATION ${CMAKE_INSTALL_MANDIR} OPTIONAL)
else()
  message(STATUS "help2man not found: no man pages (apt-get install help2man)")
endif()
# part of `all` (a second each); the main job builds pgbench and pgbench_extras
add_custom_target(pgbench_extras ALL DEPENDS ${PGBENCH_DOC_OUTPUTS})
# what an install of a build without them leaves out, said once at its end
install(CODE "set(skipped)
foreach(f ${PGBENCH_DOC_OUTPUTS})
  if(NOT EXISTS \${f})
    list(APPEND skipped \${f})
  endif()
endforeach()
if(skipped)
  message(WARNING \"pgbench: not installed, since they were not built: \${skipped}; build them with cmake --build ${CMAKE_BINARY_DIR} --target pgbench_extras\")
endif()")
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} OPTIONAL)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(DIRECTORY presets DESTINATION ${CMAKE_INSTALL_DOCDIR})
# a Debian package: cpack -G DEB in the build folder (scripts/package-check.sh checks it). It
# installs under /opt/pgbench, beside PostgreSQL's /usr/bin/pgbench rather than over it; with
# /opt/pgbench/bin first on PATH, `pgbench`, `man pgbench` and bash's completion are this one.
set(CPACK_PACKAGE_NAME pgbench)
set(CPACK_PACKAGE_VENDOR "pgbench developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "policy search benchmark (policy gradients on the cart-pole and beyond)")
set(CPACK_PACKAGE_DESCRIPTION
    "Reimplements and reproduces Riedmiller, Peters and Schaal (2007), the cart-pole benchmark of policy-gradient "
    "methods, and compares today's policy search with it on plants where every detail is pinned. Not PostgreSQL's "
    "pgbench: this package installs under /opt/pgbench.")
set(CPACK_PACKAGE_CONTACT "pgbench developers <pgbench@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /opt/pgbench)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# the run-time packages only: the C++ runtime and libc (Eigen, CLI11 and nlohmann-json are
# header-only; spdlog's compiled part is linked from libspdlog1.10-fmt9 and libfmt9; zlib1g)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)

if(PGBENCH_BUILD_TESTS AND BUILD_TESTING)
  pgbench_require(Catch2 catch2 2.13)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets for the config loader and the file readers (clang only): cmake --preset
# fuzz; see docs/cli.md.
if(PGBENCH_FUZZ)
  foreach(target fuzz_preset fuzz_set fuzz_result fuzz_job fuzz_index fuzz_optimum fuzz_paper fuzz_picks)
    add_executable(${target} fuzz/${target}.cpp)
    target_compile_options(${target} PRIVATE ${PGBENCH_WARNINGS} -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${target} PRIVATE pgbench_io)
  endforeach()
endif()
