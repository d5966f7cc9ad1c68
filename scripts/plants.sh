#!/usr/bin/env bash
# Regenerates docs/plants/*.md and docs/figures/plants/: for each plant beyond the cart-pole (the
# Dean et al. LQR, the double integrator, the double pole on a cart), the tuning sweep of every
# method by `pgbench tune` (presets/<plant>/tune-*.json: two keys, 9 configurations each, grids
# extended at an edge; 10 repeats under seed 1000), every method at its pick (scripts/apply-picks.py
# writes the picks into presets/<plant>/sweep-*.json; 20 repeats under seed 1), the best linear
# controller
# (`pgbench optimum`: exact for the LQR, a CMA-ES search of each repeat's test set for the double
# pole), and the page with each method's optimality gap. The picks live in the sweep files; a
# page marks a reported setting that is not its tuning's pick. Rerunning resumes from
# results/plants/*/jobs (not committed). About 35 minutes on 2 cores (the double pole's optimum
# search alone takes 10).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --report
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" --target pgbench
pg=build/release/pgbench
out=results/plants
mkdir -p "$out" docs/plants
page() {  # name preset-dir title levels...
  local name=$1 dir=$2 title=$3
  shift 3
  local levels=()
  for l in "$@"; do levels+=(--level "$l"); done
  $pg tune "presets/$dir/tune-$name.json" -o "$out/tuning-$name" --force
  python3 scripts/apply-picks.py "$out/tuning-$name/picks.json" "presets/$dir/sweep-$name.json"
  $pg sweep "presets/$dir/sweep-$name.json" -o "$out/$name" --force
  local optimum=()
  if [[ -f "$out/optimum-$name.json" ]]; then optimum=(--optimum "$out/optimum-$name.json"); fi
  local notes=()
  if [[ -f "docs/plants/$name-notes.md" ]]; then notes=(--notes "docs/plants/$name-notes.md"); fi
  $pg report "$out/$name" --beyond --tuning "$out/tuning-$name" --title "$title" "${levels[@]}" \
    --figure-prefix "$name" --figures "docs/figures/plants" -o "docs/plants/$name.md" \
    --command "bash scripts/plants.sh" "${optimum[@]}" "${notes[@]}"
}
# the LQR's optimum is exact and in every result file; the double pole's is searched per repeat
$pg optimum --preset presets/lqr/dean.json -o "$out/exact-dean.json"
$pg optimum --preset presets/lqr/double-integrator.json -o "$out/exact-double-integrator.json"
if [[ ! -f "$out/optimum-doublepole.json" ]]; then
  $pg optimum --preset presets/doublepole/doublepole.json --restarts 2 --evaluations 2000 \
    -o "$out/optimum-doublepole.json"
fi
page dean lqr "Every method on the Dean et al. LQR, against its exact optimum" -20 -13
page double-integrator lqr "Every method on the double integrator, against its exact optimum" -4 -3.1
page doublepole doublepole "Every method on the double pole on a cart, against the best linear controller" -120 -80
