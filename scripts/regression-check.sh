#!/usr/bin/env bash
# Regression check: run the CI-sized paper sweep and compare its results, number by number,
# with the committed golden results (pgbench compare --mode exact). Exit 0: identical;
# 1: the results changed; 2: they could not be compared.
#   scripts/regression-check.sh [PGBENCH] [GOLDEN_DIR] [SWEEP_FILE]
#   scripts/regression-check.sh --update [PGBENCH]   # after a deliberate change of results
# PGBENCH_COMPARE, if set, runs the comparison instead of PGBENCH (scripts/arm64-check.sh).
# PGBENCH_WRAPPER, if set, runs the sweep under it, e.g. PGBENCH_WRAPPER="valgrind -q --tool=none"
# (valgrind hides AVX-512, so the AVX2+FMA clones run: scripts/test.sh checks every code path).
# PGBENCH_SWEEP_ARGS, if set, adds arguments to the sweep, e.g. "--set plant.early_exit=false"
# (the path without the early exit must give the same numbers).
set -euo pipefail
cd "$(dirname "$0")/.."
update=0
if [[ "${1:-}" == --update ]]; then
  update=1
  shift
fi
# the binary: the one given, else the CI build's, else the by-hand release build's (README)
exe=${1:-build/ci/pgbench}
if [[ -z "${1:-}" && ! -x $exe && -x build/release/pgbench ]]; then exe=build/release/pgbench; fi
golden=${2:-tests/golden/ci-sweep}
sweep=${3:-presets/ci-sweep.json}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
read -ra wrapper <<<"${PGBENCH_WRAPPER:-}"
read -ra sweep_args <<<"${PGBENCH_SWEEP_ARGS:-}"
"${wrapper[@]}" "$exe" -q sweep "$sweep" -o "$out/run" --threads 2 "${sweep_args[@]}"
if [[ $update == 1 ]]; then
  rm -rf "$golden"
  mkdir -p "$golden"
  # the index and one result file per experiment: what compare reads
  cp "$out/run/index.json" "$golden/"
  for f in $(sed -n 's/^ *"file": "\(.*\)",\{0,1\}$/\1/p' "$out/run/index.json"); do cp "$out/run/$f" "$golden/"; done
  cp "$out/run/summary.csv" tests/golden/ci-sweep-summary.csv
  echo "regression-check: golden results in $golden updated from $sweep"
  exit 0
fi
# PGBENCH_COMPARE, if set, is the command that compares (a native binary beside a cross-built one)
read -ra compare <<<"${PGBENCH_COMPARE:-$exe}"
"${compare[@]}" compare "$out/run" "$golden" --mode exact
