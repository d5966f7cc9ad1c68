#!/usr/bin/env bash
# The overhead of the external-method protocol (docs/performance.md#external-methods): the
# Python ARS V1 of examples/methods against the built-in ars-v1, on the whole Dean et al. LQR
# protocol (20 repeats x 20000 episodes, the tuned nu and step of docs/plants/dean.md), runs
# alternated so that both see the same machine. Prints each run's wall time, the medians and
# their ratio, with the CPU and the SIMD code path; with GNU time (Debian's time) also the CPU
# time of each run and of the Python programs alone.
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
timer=  # GNU time (Debian's time), for the CPU figures
[[ -x /usr/bin/time ]] && timer=/usr/bin/time
run() { # one run: prints "wall cpu" in seconds (cpu: pgbench's and its programs', when GNU time is here)
  local t0 t1 cpu=nan
  t0=$(date +%s.%N)
  if [[ -n $timer ]]; then
    "$timer" -o "$out/cpu" -f '%U %S' "$exe" "${common[@]}" "$@" >/dev/null
    cpu=$(awk '{print $1 + $2}' "$out/cpu")
  else
    "$exe" "${common[@]}" "$@" >/dev/null
  fi
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" -v c="$cpu" 'BEGIN {print b - a, c}'
}
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
client=("$python" examples/methods/random_search.py)
# the programs' own CPU time, summed over the repeats, when GNU time is here to measure it
[[ -n $timer ]] && client=("$timer" -a -o "$out/client" -f "'%U %S'" "${client[@]}")
builtin=() external=() builtin_cpu=() external_cpu=() client_cpu=()
for ((i = 1; i <= rounds; i++)); do
  read -r w c < <(run --method ars-v1 --set estimator.ars.noise=0.01 --set estimator.ars.step_size=0.0001 \
    -o "$out/builtin.json")
  builtin+=("$w") builtin_cpu+=("$c")
  rm -f "$out/client"
  read -r w c < <(run --command "${client[*]}" --set estimator.external.args.nu=0.01 \
    --set estimator.external.args.alpha=0.0001 -o "$out/external.json")
  external+=("$w") external_cpu+=("$c")
  client_cpu+=("$([[ -f $out/client ]] && awk '{s += $1 + $2} END {print s}' "$out/client" || echo nan)")
  printf 'round %d: ars-v1 %.2f s (CPU %.2f s), random_search.py %.2f s (CPU %.2f s, of which its programs %.2f s)\n' \
    "$i" "${builtin[-1]}" "${builtin_cpu[-1]}" "${external[-1]}" "${external_cpu[-1]}" "${client_cpu[-1]}"
done
b=$(printf '%s\n' "${builtin[@]}" | median)
e=$(printf '%s\n' "${external[@]}" | median)
printf 'median of %d: ars-v1 %.2f s, random_search.py %.2f s, ratio %.2f\n' "$rounds" "$b" "$e" "$(awk -v e="$e" -v b="$b" 'BEGIN {print e / b}')"
bc=$(printf '%s\n' "${builtin_cpu[@]}" | median)
pc=$(printf '%s\n' "${client_cpu[@]}" | median)
printf 'median CPU: ars-v1 %.2f s; the Python programs alone %.2f s, %.2f times the whole built-in run\n' "$bc" "$pc" \
  "$(awk -v p="$pc" -v b="$bc" 'BEGIN {print p / b}')"
"$exe" --version | head -1
grep -m1 'model name' /proc/cpuinfo | sed 's/.*: /cpu: /'
