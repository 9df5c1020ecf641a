#!/usr/bin/env bash
# One shard of the paper's evaluation per Slurm array task.
#
#   sbatch --array=0-$((N-1)) scripts/slurm-bench.sh OUT [BENCH OPTIONS...]
#
# Task K runs `pickmilp bench BENCH OPTIONS --shard K/N --out OUT/shard-K`, N being the size
# of the array (SLURM_ARRAY_TASK_COUNT; PICKMILP_SHARDS overrides it). When every task has
# ended, merge them on any node:
#
#   pickmilp bench merge OUT/merged OUT/shard-*
#
# A task that was stopped (time limit, preemption) resumes when resubmitted with the same
# arguments: `sbatch --array=K ...` with PICKMILP_SHARDS=N. OUT must be on a file system
# the nodes share. PICKMILP is the binary (default: `pickmilp` on PATH, else
# target/release/pickmilp of the submitting checkout). Give `--threads T` with
# `#SBATCH --cpus-per-task=T` (both 1 by default: the paper's timings are single-threaded).
#SBATCH --job-name=pickmilp-bench
#SBATCH --cpus-per-task=1
#SBATCH --output=pickmilp-bench-%A_%a.log
set -euo pipefail

if [ $# -lt 1 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 OUT [BENCH OPTIONS...]" >&2
  exit 2
fi
out=$1
shift
task=${SLURM_ARRAY_TASK_ID:?"run as a Slurm job array (sbatch --array=0-(N-1) ...), or set SLURM_ARRAY_TASK_ID"}
shards=${PICKMILP_SHARDS:-${SLURM_ARRAY_TASK_COUNT:?"set PICKMILP_SHARDS to the number of shards"}}
case $task$shards in
  *[!0-9]*) echo "$0: task $task and shard count $shards must be whole numbers" >&2; exit 2 ;;
esac
if [ "$task" -ge "$shards" ]; then
  echo "$0: task $task is outside an array of $shards shards (use --array=0-$((shards - 1)))" >&2
  exit 2
fi
root=${SLURM_SUBMIT_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
pickmilp=${PICKMILP:-$(command -v pickmilp || echo "$root/target/release/pickmilp")}
exec "$pickmilp" bench "$@" --shard "$task/$shards" --out "$out/shard-$task"
