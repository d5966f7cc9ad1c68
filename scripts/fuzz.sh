#!/usr/bin/env bash
# Runs the libFuzzer targets of the config loader for SECONDS each (default 30), seeded with
# the presets and fuzz/corpus; the learned corpus is kept in build/fuzz/corpus-*. Exit non-zero
# when a target finds a crash, a leak or a sanitizer report. Build first:
#   cmake --preset fuzz && cmake --build --preset fuzz -j2
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
dir=build/fuzz
for target in fuzz_preset fuzz_set; do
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
exit $status
