#!/bin/bash
# One array task of a declutter batch on Slurm: shard $SLURM_ARRAY_TASK_ID of N, into OUT/shard_<id>/.
# Submitted by tools/slurm/submit.sh (read it first); by hand:
#   sbatch --array=0-3 tools/slurm/batch.sbatch /abs/build/declutter /shared/out 4 --count 1000 --seed 0
# Arguments: DECLUTTER OUT SHARDS [declutter batch options: --count, --objects, --seed, run options].
# SHARDS is passed explicitly rather than read from $SLURM_ARRAY_TASK_COUNT, because a resubmission
# of some tasks only (--array=2,5) has a smaller task count but must keep the same shard split.
# Each task is resumable: a resubmitted task runs only its shard's episodes without a finished record.
#SBATCH --job-name=declutter-batch
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ "$#" -lt 3 ]; then
  echo "usage: sbatch --array=0-(N-1) batch.sbatch DECLUTTER OUT N [batch options]" >&2
  exit 2
fi
declutter="$1" out="$2" shards="$3"
shift 3
task="${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-$((shards - 1))}"
echo "declutter batch shard $task/$shards on $(hostname), job ${SLURM_ARRAY_JOB_ID:-?}_$task, ${SLURM_CPUS_PER_TASK:-1} CPU(s)"
# exec: scancel's SIGTERM reaches the batch itself, which stops its episodes and records no verdict
# for them (they run again on resubmission).
exec "$declutter" batch "$@" --shard "$task/$shards" --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$out/shard_$task"
