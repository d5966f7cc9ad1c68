#!/bin/bash
# The merge of a sharded sweep: submit it with --dependency=afterok:ARRAY_JOB_ID.
#   usage: sbatch --dependency=afterok:ID merge.sbatch PGBENCH OUT
#SBATCH --job-name=pgbench-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-merge-%j.out
set -euo pipefail
exec "$1" merge "$2"
