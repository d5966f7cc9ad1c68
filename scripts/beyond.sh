#!/usr/bin/env bash
# Regenerates docs/beyond.md and docs/figures/beyond/ from scratch: the tuning sweep of the new
# methods (presets/beyond/tuning.json, 10 repeats x 50,000 episodes under seed 1000), then every
# method at its tuned setting beside the paper's best (presets/beyond/sweep.json, 20 repeats x
# 50,000 episodes, noise-free and noisy), then the page. About 35 minutes on 2 cores after the
# build (measured: the tuning 988 s, the sweep 1,014 s; docs/beyond.md gives the sweep's time). The tuned settings live in the method presets; the
# page marks each tuning pick and says whether the reported experiment uses it. Rerunning
# resumes from results/beyond-tuning/jobs and results/beyond/jobs (not committed).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --report
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
build/release/pgbench sweep presets/beyond/tuning.json -o results/beyond-tuning --force
build/release/pgbench sweep presets/beyond/sweep.json -o results/beyond --force
# the best linear controller of each repeat's test set on both tasks (shared with reproduce.sh)
mkdir -p results/optimum
for f in cartpole:0 cartpole-noisy:0.05; do
  if [[ ! -f results/optimum/${f%%:*}.json ]]; then
    build/release/pgbench optimum --restarts 3 --evaluations 5000 --set "plant.noise_level=${f##*:}" \
      -o "results/optimum/${f%%:*}.json"
  fi
done
build/release/pgbench report results/beyond --beyond --tuning results/beyond-tuning --notes docs/beyond-notes.md \
  -o docs/beyond.md --figures docs/figures/beyond --command "bash scripts/beyond.sh" \
  --optimum results/optimum/cartpole.json --optimum results/optimum/cartpole-noisy.json
