#!/usr/bin/env bash
# Runs the libFuzzer targets for SECONDS each (default 30): the config loader and the --set
# parser, seeded with the presets and fuzz/corpus, and the readers of the files pgbench reads
# back (results, job files, sweep indexes, optimum results, the paper's numbers, tune's picks), seeded with the
# golden files, docs/paper-numbers.json and the files a short run of PGBENCH (default
# build/ci/pgbench) writes. The learned corpus is kept in build/fuzz/corpus-*. Exit non-zero when
# a target finds a crash, a leak or a sanitizer report. Build first:
#   cmake --preset fuzz && cmake --build --preset fuzz -j2
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
pgbench=${2:-build/ci/pgbench}
dir=build/fuzz
readers=(fuzz_result fuzz_job fuzz_index fuzz_optimum fuzz_paper fuzz_picks)
for target in fuzz_preset fuzz_set "${readers[@]}"; do
  [[ -x $dir/$target ]] || { echo "fuzz.sh: $dir/$target is not built (cmake --preset fuzz && cmake --build --preset fuzz)" >&2; exit 2; }
done
mkdir -p "$dir/corpus-preset" "$dir/corpus-set" "$dir/seeds-preset"
# seeds: every preset and every JSON file of the bad-input corpus
find presets -name '*.json' -exec cp {} "$dir/seeds-preset/" \;
python3 - "$dir/seeds-preset" <<'PY' 2>/dev/null || true
import json, sys, os
for i, c in enumerate(json.load(open("tests/bad-inputs/cases.json"))):
    for name, text in c["files"].items():
        if name.endswith(".json"):
            open(os.path.join(sys.argv[1], "bad-%d-%s" % (i, name)), "w").write(text)
PY
status=0
run() {
  local target=$1 corpus=$2 seeds=$3
  echo "fuzz.sh: $target for ${seconds}s"
  if ! "$dir/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$dir/" "$corpus" "$seeds" > "$dir/$target.log" 2>&1; then
    echo "fuzz.sh: $target FAILED; see $dir/$target.log" >&2
    tail -40 "$dir/$target.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$dir/$target.log" | sed "s/^/  $target /"
  fi
}
run fuzz_preset "$dir/corpus-preset" "$dir/seeds-preset"
run fuzz_set "$dir/corpus-set" fuzz/corpus/set
# the readers' seeds: what pgbench writes (a sweep with its job files, a train result, an
# optimum of the LQR and of the cart-pole) and the golden results
seeds=$dir/seeds-files
rm -rf "$seeds"
mkdir -p "$seeds"/{result,job,index,optimum,paper,picks}
if [[ -x $pgbench ]]; then
  # the job files: presets/quick.json with 2 repeats of 100 episodes (fuzz/fuzz_job.cpp's config)
  "$pgbench" -q sweep --preset presets/quick.json --seeds 2 --episodes 100 -o "$seeds/sweep" --threads 2
  cp "$seeds"/sweep/jobs/run/*.json "$seeds/job/"
  cp "$seeds/sweep/run.json" "$seeds/result/"
  cp "$seeds/sweep/index.json" "$seeds/index/"
  "$pgbench" -q train --preset presets/lqr/dean.json --method ars-v2 --seeds 2 --episodes 200 -o "$seeds/result/ars.json"
  "$pgbench" -q optimum --preset presets/lqr/dean.json -o "$seeds/optimum/lqr.json"
  "$pgbench" -q optimum --preset presets/quick.json --repeats 2 --restarts 1 --evaluations 40 -o "$seeds/optimum/cartpole.json"
else
  echo "fuzz.sh: $pgbench is not built; the readers are seeded with the golden files alone" >&2
fi
cp tests/golden/ci-sweep/index.json "$seeds/index/golden.json"
for f in tests/golden/ci-sweep/*.json; do [[ $(basename "$f") == index.json ]] || cp "$f" "$seeds/result/"; done
cp docs/paper-numbers.json "$seeds/paper/"
cp fuzz/corpus/picks/*.json "$seeds/picks/"
for kind in result job index optimum paper picks; do
  mkdir -p "$dir/corpus-$kind"
  run "fuzz_$kind" "$dir/corpus-$kind" "$seeds/$kind"
done
exit $status
