#!/usr/bin/env bash
# Regenerates docs/beyond.md and docs/figures/beyond/ from scratch: the tuning sweep of the new
# methods (presets/beyond/tuning.json, 10 repeats x 50,000 episodes under seed 1000), then every
# method at its tuned setting beside the paper's best (presets/beyond/sweep.json, 20 repeats x
# 50,000 episodes, noise-free and noisy), then the page. About 6 minutes on 2 cores
# (docs/beyond.md gives the sweep's time). The tuned settings live in the method presets; the
# page marks each tuning pick and says whether the reported experiment uses it. Rerunning
# resumes from results/beyond-tuning/jobs and results/beyond/jobs (not committed).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --report
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
build/release/pgbench sweep presets/beyond/tuning.json -o results/beyond-tuning --force
build/release/pgbench sweep presets/beyond/sweep.json -o results/beyond --force
build/release/pgbench report results/beyond --beyond --tuning results/beyond-tuning --notes docs/beyond-notes.md
