#!/usr/bin/env bash
# The overhead of the external-method protocol (docs/performance.md#external-methods): the
# Python ARS V1 of examples/methods against the built-in ars-v1, on the whole Dean et al. LQR
# protocol (20 repeats x 20000 episodes, the tuned nu and step of docs/plants/dean.md), runs
# alternated so that both see the same machine. Prints each run's wall time, the medians and
# their ratio, with the CPU and the SIMD code path.
#   bench/external-overhead.sh [PGBENCH] [ROUNDS] [THREADS]
#     PGBENCH  the binary (default build/release/pgbench, else build/ci/pgbench)
#     ROUNDS   runs of each (default 3); THREADS: --threads (default 2)
#     PYTHON   environment: the interpreter with numpy (default /usr/bin/python3)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${1:-build/release/pgbench}
[[ -x $exe ]] || exe=build/ci/pgbench
rounds=${2:-3}
threads=${3:-2}
python=${PYTHON:-/usr/bin/python3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
common=(train --preset presets/lqr/dean.json --seeds 20 --threads "$threads" -q)
seconds() { # the wall time of one run, in seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$exe" "${common[@]}" "$@" >/dev/null
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}'
}
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
builtin=() external=()
for ((i = 1; i <= rounds; i++)); do
  builtin+=("$(seconds --method ars-v1 --set estimator.ars.noise=0.01 --set estimator.ars.step_size=0.0001 \
    -o "$out/builtin.json")")
  external+=("$(seconds --command "$python examples/methods/random_search.py" \
    --set estimator.external.args.nu=0.01 --set estimator.external.args.alpha=0.0001 -o "$out/external.json")")
  printf 'round %d: ars-v1 %.2f s, random_search.py %.2f s\n' "$i" "${builtin[-1]}" "${external[-1]}"
done
b=$(printf '%s\n' "${builtin[@]}" | median)
e=$(printf '%s\n' "${external[@]}" | median)
printf 'median of %d: ars-v1 %.2f s, random_search.py %.2f s, ratio %.2f\n' "$rounds" "$b" "$e" "$(awk -v e="$e" -v b="$b" 'BEGIN {print e / b}')"
"$exe" --version | head -1
grep -m1 'model name' /proc/cpuinfo | sed 's/.*: /cpu: /'
