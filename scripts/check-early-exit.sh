#!/usr/bin/env bash
# The early exit of settled episodes changes no number: `pgbench evaluate` of a good, a slow and
# a poor controller, over long episodes, with plant.early_exit on and off, must give the same
# result file but for its context (the command line and the times).
#   scripts/check-early-exit.sh [PGBENCH]
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${1:-build/ci/pgbench}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for gains in 66.38,17.2,10.0,11.11 30.61,7.77,0.45,1.72 20,3,0.3,1 5,0.5,0.5,0.5; do
  for exit in true false; do
    "$exe" -q evaluate --gains "$gains" --episodes 500 --steps 5000 --set plant.early_exit=$exit -o "$out/$exit.json"
  done
  python3 - "$out/true.json" "$out/false.json" "$gains" <<'PY'
import json, sys
on, off = (json.load(open(p)) for p in sys.argv[1:3])
for doc in (on, off):
    del doc["context"]
if on != off:
    keys = [k for k in on if on.get(k) != off.get(k)]
    sys.exit(f"check-early-exit: gains {sys.argv[3]}: the early exit changed {keys}")
PY
done
echo "check-early-exit: 4 controllers x 500 episodes x 5000 steps: the same results with and without the early exit"
