#!/usr/bin/env bash
# End-to-end test of sharded sweeps (docs/cluster.md), bounded in time and on loopback only:
#   1. GNU parallel runs the shards (--shard i/N) and, separately, the commands of --list, each
#      with --joblog and --resume; `pgbench merge` must give the single-process results.
#   2. A one-node Slurm cluster (munge, slurmctld, slurmd started here without systemd, on
#      127.0.0.1) runs the sweep as an array job with a dependent merge job (sweep.sbatch,
#      merge.sbatch); the merged results must equal the single-process run byte for byte.
# Results are compared outside their `context` block. Daemons this script starts are stopped by
# their process ids on any exit. Where Slurm cannot be installed or its daemons do not come up,
# the Slurm part reports SKIPPED with the reason and the script exits 77 (after the GNU parallel
# part has passed); any real failure exits 1.
#   usage: tests/cluster/run.sh PATH/TO/pgbench
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[[ $# -ge 1 && -x $1 ]] || { echo "usage: $0 PATH/TO/pgbench" >&2; exit 2; }
pgbench=$(realpath "$1")
t0=$(date +%s.%N)
work=$(mktemp -d /tmp/pgbench-cluster.XXXXXX)
chmod 755 "$work"
daemon_pids=()
slurm_started=0

say() { echo "cluster: $*"; }
elapsed() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }

cleanup() {
  if ((slurm_started)); then
    timeout 10 scancel --quiet --user=root >/dev/null 2>&1 || true
    for _ in $(seq 50); do
      [[ -z $(timeout 5 squeue -h 2>/dev/null) ]] && break
      sleep 0.2
    done
  fi
  local p
  for p in "${daemon_pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${daemon_pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  if [[ ${PGBENCH_KEEP_CLUSTER_DIR:-0} == 1 ]]; then say "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() {
  say "FAILED: $*"
  local f
  for f in "$work"/*.log "$work"/slurm/*.out "$work"/slurm-out/*.out; do
    [[ -f $f ]] && { echo "--- $f (last lines)"; tail -n 15 "$f"; }
  done
  exit 1
}
skip_slurm() {
  say "slurm e2e SKIPPED: $*"
  exit 77
}

# a result folder as text without its context blocks, file by file
strip_context() { sed '/^  "context": {/,/^  },/d' "$1"; }
same_results() {  # REF OTHER LABEL
  local f n=0
  for f in "$1"/*.json "$1"/summary.csv "$1"/summary.md; do
    [[ -f $2/$(basename "$f") ]] || fail "$3: $(basename "$f") missing in $2"
    cmp -s <(strip_context "$f") <(strip_context "$2/$(basename "$f")") || fail "$3: $(basename "$f") differs"
    n=$((n + 1))
  done
  say "$3: $n result files byte-identical to the single-process run outside context"
}

# the tiny sweep: 2 experiments x 2 repeats x 100 episodes = 4 jobs
sweep="$work/sweep.json"
cat >"$sweep" <<'JSON'
{"set": {"protocol.repeats": 2, "protocol.episodes": 100},
 "experiments": [{"name": "vpg-rprop", "set": {"estimator.method": "vpg", "updater.name": "rprop"}},
                 {"name": "enac-gd", "set": {"estimator.method": "enac", "updater.name": "gd"}}]}
JSON
timeout 60 "$pgbench" -q sweep "$sweep" -o "$work/ref" --threads 1 || fail "single-process sweep"
[[ $(timeout 30 "$pgbench" sweep "$sweep" -o "$work/ref" --list | wc -l) == 4 ]] || fail "--list: expected 4 jobs"

# ---- 1. GNU parallel --------------------------------------------------------------------------
install_missing() {
  local missing=() p
  for p in "$@"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
  ((${#missing[@]})) || return 0
  say "installing ${missing[*]}"
  { timeout 300 apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive timeout 600 apt-get install -y -qq --no-install-recommends "${missing[@]}"; } \
    >"$work/apt.log" 2>&1
}
t_par=$(date +%s.%N)
install_missing parallel || fail "apt-get install parallel (see $work/apt.log)"
# shards: one parallel job per shard
timeout 120 parallel --will-cite --halt now,fail=1 -j2 --joblog "$work/shards.joblog" --resume \
  "$pgbench" -q sweep "$sweep" -o "$work/par" --threads 1 --shard {}/3 ::: 0 1 2 >"$work/parallel.log" 2>&1 ||
  fail "parallel: shards"
[[ $(tail -n +2 "$work/shards.joblog" | wc -l) == 3 ]] || fail "parallel: joblog has not 3 entries"
timeout 60 "$pgbench" -q merge "$work/par" >"$work/merge-par.log" 2>&1 || fail "merge of the parallel shards"
same_results "$work/ref" "$work/par" "GNU parallel, 3 shards + merge"
# --resume: a second run of the same joblog runs nothing
timeout 60 parallel --will-cite -j2 --joblog "$work/shards.joblog" --resume \
  "$pgbench" -q sweep "$sweep" -o "$work/par" --threads 1 --shard {}/3 ::: 0 1 2 || fail "parallel --resume"
[[ $(tail -n +2 "$work/shards.joblog" | wc -l) == 3 ]] || fail "parallel --resume ran shards again"
# one parallel job per job of --list
timeout 30 "$pgbench" sweep "$sweep" -o "$work/parl" --list | cut -f4 >"$work/jobs.txt" || fail "--list"
timeout 120 parallel --will-cite --halt now,fail=1 -j2 --joblog "$work/list.joblog" --resume <"$work/jobs.txt" \
  >>"$work/parallel.log" 2>&1 || fail "parallel: --list commands"
timeout 60 "$pgbench" -q merge "$work/parl" >>"$work/merge-par.log" 2>&1 || fail "merge of the --list jobs"
same_results "$work/ref" "$work/parl" "GNU parallel, 4 --list jobs + merge"
say "GNU parallel e2e PASSED in $(elapsed "$t_par") s"

# ---- 2. Slurm ---------------------------------------------------------------------------------
t_slurm=$(date +%s.%N)
install_missing slurmctld slurmd slurm-client munge || skip_slurm "apt-get install slurmctld slurmd slurm-client munge failed (see apt.log)"
for b in munged slurmctld slurmd sbatch squeue scontrol; do
  command -v "$b" >/dev/null || skip_slurm "$b not found after installing the packages"
done
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/slurm" "$work/slurm-out"
chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge/munge.key"
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge.log" --seed-file="$work/munge/seed" ||
  skip_slurm "munged did not start (see munge.log)"
for _ in $(seq 50); do [[ -s $work/munge/munged.pid ]] && break; sleep 0.1; done
[[ -s $work/munge/munged.pid ]] || skip_slurm "munged wrote no pid file"
daemon_pids+=("$(cat "$work/munge/munged.pid")")
# two free-looking ports on loopback for this run
port=$((20000 + RANDOM % 20000))
export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=pgbenchci
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/socket
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=600
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=10 State=UP
CONF
slurmctld -D -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
daemon_pids+=("$!")
slurmd -D -N localhost -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
daemon_pids+=("$!")
slurm_started=1
up=0
for _ in $(seq 60); do
  for p in "${daemon_pids[@]}"; do kill -0 "$p" 2>/dev/null || skip_slurm "a daemon exited at start (pid $p; see slurmctld.log, slurmd.log)"; done
  [[ $(timeout 5 sinfo -h -o %t 2>/dev/null) == idle* ]] && { up=1; break; }
  sleep 0.5
done
((up)) || skip_slurm "the node did not become idle within 30 s (see slurmctld.log, slurmd.log)"
say "slurm: munged, slurmctld and slurmd up on 127.0.0.1:$port in $(elapsed "$t_slurm") s (pids ${daemon_pids[*]})"

# the array (3 shards) and the merge that waits for it, as in docs/cluster.md
cd "$work/slurm-out"
array=$(timeout 30 sbatch --parsable --array=0-2 "$here/sweep.sbatch" "$pgbench" "$sweep" "$work/slurm") ||
  fail "sbatch of the array"
array=${array%%;*}
merge=$(timeout 30 sbatch --parsable --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
  "$here/merge.sbatch" "$pgbench" "$work/slurm") || fail "sbatch of the merge"
merge=${merge%%;*}
say "slurm: submitted array job $array (3 tasks) and merge job $merge (afterok:$array)"
state=""
for _ in $(seq 240); do
  state=$(timeout 5 scontrol show job "$merge" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2)
  case $state in
    COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE) break ;;
  esac
  sleep 0.5
done
[[ $state == COMPLETED ]] || fail "merge job $merge ended as '${state:-unknown}' (array: $(timeout 5 scontrol show job "$array" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr '\n' ' '))"
for task in 0 1 2; do
  s=$(timeout 5 scontrol show job "${array}_$task" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1)
  [[ $s == JobState=COMPLETED ]] || fail "array task $task: $s"
done
[[ $(ls "$work/slurm-out"/slurm-"$array"_*.out 2>/dev/null | wc -l) == 3 ]] || fail "expected the output files of 3 array tasks"
same_results "$work/ref" "$work/slurm" "Slurm array of 3 shards + dependent merge"
say "slurm e2e PASSED in $(elapsed "$t_slurm") s (daemons started and stopped by this script)"
say "all cluster tests PASSED in $(elapsed "$t0") s"
