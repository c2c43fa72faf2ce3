#!/usr/bin/env bash
# Submits a declutter batch to Slurm as a job array (one shard per task) plus a dependent merge job.
#
#   tools/slurm/submit.sh --tasks N --out DIR [--array LIST] [--cpus C] [--declutter PATH]
#                         [--sbatch "EXTRA SBATCH OPTIONS"] -- BATCH OPTIONS
#
#   --tasks N      shards = array tasks 0..N-1 (episode i runs in task i % N)
#   --out DIR      on a filesystem every node sees; shard i writes DIR/shard_i/, the merge DIR/merged/,
#                  Slurm's logs go to DIR/slurm/
#   --array LIST   submit only these tasks (e.g. 2 or 1,3): to resubmit failed or cancelled tasks;
#                  each re-runs only its episodes without a finished record (add --retry-failed to the
#                  batch options to re-run crashed or timed-out ones too)
#   --cpus C       CPUs per task = parallel episodes per task (default 1)
#   --declutter P  the declutter binary (default: build/declutter of this checkout)
#   --sbatch "..." extra sbatch options for both jobs (partition, account, time limit, ...)
#   BATCH OPTIONS  `declutter batch` options: --count K --objects A..B --seed S [run options]
#
# Prints "array_job=ID" and "merge_job=ID". Example (tools/slurm/local-cluster.sh for a local cluster):
#   tools/slurm/submit.sh --tasks 4 --out /shared/exp1 -- --count 1000 --objects 3..10 --seed 0
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
tasks="" out="" array="" cpus=1 declutter="$here/../../build/declutter" extra=""
while [ "$#" -gt 0 ]; do
  case "$1" in
    --tasks) tasks="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --array) array="$2"; shift 2 ;;
    --cpus) cpus="$2"; shift 2 ;;
    --declutter) declutter="$2"; shift 2 ;;
    --sbatch) extra="$2"; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "submit.sh: unknown option '$1' (batch options go after --)" >&2; exit 2 ;;
  esac
done
if ! [[ "$tasks" =~ ^[1-9][0-9]*$ ]]; then echo "submit.sh: --tasks N (N >= 1) is required" >&2; exit 2; fi
if [ -z "$out" ]; then echo "submit.sh: --out DIR is required" >&2; exit 2; fi
if [ ! -x "$declutter" ]; then echo "submit.sh: $declutter is not an executable (build first, or --declutter PATH)" >&2; exit 2; fi
for opt in "$@"; do
  case "$opt" in --shard|--out|--jobs) echo "submit.sh: $opt is set per task; leave it out of the batch options" >&2; exit 2 ;; esac
done
command -v sbatch > /dev/null || { echo "submit.sh: sbatch not found (Slurm is not installed)" >&2; exit 6; }
mkdir -p "$out/slurm"
out="$(cd "$out" && pwd)"
declutter="$(cd "$(dirname "$declutter")" && pwd)/$(basename "$declutter")"
[ -n "$array" ] || array="0-$((tasks - 1))"
# shellcheck disable=SC2086
array_job="$(sbatch --parsable $extra --array="$array" --cpus-per-task="$cpus" --output="$out/slurm/task_%a.out" \
  "$here/batch.sbatch" "$declutter" "$out" "$tasks" "$@")"
array_job="${array_job%%;*}"
# shellcheck disable=SC2086
merge_job="$(sbatch --parsable $extra --dependency="afterany:$array_job" --output="$out/slurm/merge_%j.out" \
  "$here/merge.sbatch" "$declutter" "$out" "$tasks")"
merge_job="${merge_job%%;*}"
echo "array_job=$array_job"
echo "merge_job=$merge_job"
echo "submit.sh: array job $array_job (tasks $array of 0-$((tasks - 1))), merge job $merge_job -> $out/merged" >&2
