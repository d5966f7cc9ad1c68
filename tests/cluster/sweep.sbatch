#!/bin/bash
# One task of a Slurm job array = one shard of a pgbench sweep. pgbench reads
# SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT itself and runs the
# jobs whose index is (task - min) mod count; each writes its job file atomically into OUT.
#   usage: sbatch --array=0-(N-1) sweep.sbatch PGBENCH SWEEP_FILE OUT [more sweep flags]
#SBATCH --job-name=pgbench-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
pgbench=$1 sweep=$2 out=$3
shift 3
exec "$pgbench" sweep "$sweep" -o "$out" --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
