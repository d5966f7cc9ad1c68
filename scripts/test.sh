#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build with warnings as errors, and run the
# whole test suite through CTest; then the same suite under AddressSanitizer+UBSan and the
# thread-pool tests under ThreadSanitizer, the results of every SIMD code path against the golden
# ones (AVX-512, AVX2, portable, and an arm64 cross build under qemu-user), and the fuzz targets
# briefly (skip those with PGBENCH_FAST=1). The install and the Debian package are checked too.
set -euo pipefail
cd "$(dirname "$0")/.."
unset PGBENCH_WRAPPER  # set below for the one run under valgrind
# each phase's wall time, printed as it ends (CI should stay near 25 minutes on 2 cores)
phase_start=$SECONDS
phase() { echo "test.sh: [$((SECONDS / 60))m$((SECONDS % 60))s] $1 took $((SECONDS - phase_start)) s" >&2; phase_start=$SECONDS; }
bash scripts/install-deps.sh --test
phase "install-deps"
jobs=$(nproc)
# formatting is part of the build: every C++ file must be as clang-format leaves it
if command -v clang-format >/dev/null; then
  unformatted=$(git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run -Werror 2>&1 | grep -c "error:" || true)
  if [[ "$unformatted" != 0 ]]; then
    echo "test.sh: clang-format would change $unformatted places; run: git ls-files '*.cpp' '*.hpp' | xargs clang-format -i" >&2
    exit 1
  fi
fi
# the architecture: includes follow the layer order, only the CLI prints, no hard-coded state
# dimension outside a plant's own files (docs/extending.md#layers)
bash scripts/check-architecture.sh
cmake --preset ci >/dev/null
cmake --build --preset ci -j"$jobs"
phase "release build"
# CTest's discovery splits names at ';': every Catch2 case must reach CTest
cases=$({ build/ci/tests/pgbench_tests --list-test-names-only || true; } | grep -c .)  # Catch2 v2 exits with the count
registered=$(ctest --preset ci -N | sed -n 's/^Total Tests: //p')
if [[ "$cases" != "$registered" ]]; then
  echo "test.sh: $cases Catch2 test cases but $registered CTest tests (a ';' or an unbalanced bracket in a test name?)" >&2
  exit 1
fi
ctest --preset ci -j"$jobs"
phase "release tests"
# the CI-sized paper sweep must reproduce the committed golden results number for number
bash scripts/regression-check.sh build/ci/pgbench
# and so must the path without the early exit of settled episodes, and evaluate with and
# without it gives the same costs, lengths and failures (docs/performance.md#early-exit)
PGBENCH_SWEEP_ARGS="--set plant.early_exit=false" bash scripts/regression-check.sh build/ci/pgbench
bash scripts/check-early-exit.sh build/ci/pgbench
phase "regression check"
# every console example of README.md and docs/*.md prints what the document shows
# (scripts/check-docs.py build/ci/pgbench --update regenerates them)
python3 scripts/check-docs.py build/ci/pgbench
phase "docs examples"
# cmake --install and the Debian package: files, Depends, and the unpacked binary runs
bash scripts/package-check.sh build/ci
phase "install and package"
if [[ "${PGBENCH_FAST:-0}" != 1 ]]; then
  cmake --preset debug >/dev/null
  cmake --build --preset debug -j"$jobs"
  phase "asan+ubsan build"
  ctest --preset debug -j"$jobs" -LE slow
  phase "asan+ubsan tests"
  cmake --preset tsan >/dev/null
  cmake --build --preset tsan -j"$jobs"
  phase "tsan build"
  ctest --preset tsan -j"$jobs" -R "runner|determinism"
  phase "tsan tests"
  # Every SIMD code path gives the golden results (made by the widest clone this CPU has) bit for
  # bit (src/core/simd.hpp): the tsan build has no clones, so it runs the portable code, with
  # std::fma as glibc's fma(); under valgrind, which hides AVX-512, the AVX2+FMA clones run.
  bash scripts/regression-check.sh build/tsan/pgbench
  build/ci/pgbench --version
  vg_path=$(valgrind -q --tool=none build/ci/pgbench --version)
  echo "under valgrind: $vg_path"
  if [[ $vg_path != *"SIMD code path x86-64-v3"* ]]; then
    echo "test.sh: under valgrind the x86-64-v3 clones should run; the AVX2 path is not checked" >&2
    exit 1
  fi
  PGBENCH_WRAPPER="valgrind -q --tool=none" bash scripts/regression-check.sh build/ci/pgbench
  phase "regression check, portable and AVX2 paths"
  # the arm64 build (Debian's cross compiler) gives the golden numbers under qemu-user, bit for bit
  bash scripts/arm64-check.sh
  phase "arm64 cross build and regression check"
  # libFuzzer on the preset loader and the --set parser, briefly (docs/cli.md#fuzzing)
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j"$jobs"
  phase "fuzz build"
  bash scripts/fuzz.sh "${PGBENCH_FUZZ_SECONDS:-20}"
  phase "fuzz"
fi
# ---- sharded sweeps end to end: GNU parallel and a one-node Slurm cluster on 127.0.0.1 ---------
# tests/cluster/run.sh (docs/cluster.md) installs slurmctld, slurmd, slurm-client and munge if
# missing, starts and stops its own daemons, and compares merged shards with a single-process
# run byte for byte. Exit 77: the Slurm daemons cannot start on this machine; the script has
# printed "slurm e2e SKIPPED: <reason>" (a visible skip, not a pass). Anything else non-zero fails.
cluster_rc=0
bash tests/cluster/run.sh build/ci/pgbench || cluster_rc=$?
if [[ $cluster_rc != 0 && $cluster_rc != 77 ]]; then exit "$cluster_rc"; fi
phase "cluster end to end"
