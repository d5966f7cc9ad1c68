#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job: the paper's
# VPG-Rprop experiment (20 repeats x 50,000 episodes) into results/vpg-rprop.json (+ .csv).
set -euo pipefail
cd "$(dirname "$0")/.."
# only what the job runs and `cmake --install build/release` installs: the run-time packages,
# the pgbench target and its man pages and completions (no tests, no Catch2)
bash scripts/install-deps.sh --run
cmake --preset release -DBUILD_TESTING=OFF >/dev/null
cmake --build --preset release -j"$(nproc)" --target pgbench pgbench_extras
mkdir -p results
build/release/pgbench train --method vpg --update rprop -o results/vpg-rprop.json --csv results/vpg-rprop.csv
