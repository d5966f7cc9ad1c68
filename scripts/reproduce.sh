#!/usr/bin/env bash
# Regenerates docs/reproduction.md and docs/figures/ from scratch: every experiment of the paper
# (presets/paper/sweep.json, 20 repeats x 50,000 episodes), then the report. 294 s of CPU time,
# 2.5 minutes on 2 cores (docs/performance.md). Rerunning resumes from results/paper/jobs. Results go to results/paper/ (not
# committed).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --report
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
build/release/pgbench sweep presets/paper/sweep.json -o results/paper --force
# the best linear controller of each repeat's test set, noise-free and noisy (Table IV): the
# tables' optimality-gap column (about 3 minutes)
mkdir -p results/optimum
build/release/pgbench optimum --restarts 3 --evaluations 5000 -o results/optimum/cartpole.json
build/release/pgbench optimum --restarts 3 --evaluations 5000 --set plant.noise_level=0.05 \
  -o results/optimum/cartpole-noisy.json
build/release/pgbench report results/paper -o docs/reproduction.md --figures docs/figures \
  --command "bash scripts/reproduce.sh" \
  --notes docs/reproduction-notes.md --optimum results/optimum/cartpole.json \
  --optimum results/optimum/cartpole-noisy.json
