#!/usr/bin/env bash
# Regenerates docs/beyond.md and docs/figures/beyond/ from scratch: the tuning of the new methods
# by `pgbench tune` (presets/beyond/tune.json: each method over two keys on 9 configurations,
# grids extended at an edge; 10 repeats x 50,000 episodes under seed 1000), every method at its
# pick beside the paper's best (scripts/apply-picks.py writes the picks into
# presets/beyond/sweep.json; 20 repeats x 50,000 episodes under seed 1, noise-free and noisy), the
# best linear controller of each repeat's test set, then the page. The page marks a reported
# setting that is not its tuning's pick; docs/beyond.md gives the sweep's time. Rerunning resumes
# from results/beyond-tuning/jobs and results/beyond/jobs (not committed).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --report
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
build/release/pgbench tune presets/beyond/tune.json -o results/beyond-tuning --force
python3 scripts/apply-picks.py results/beyond-tuning/picks.json presets/beyond/sweep.json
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
