#!/bin/bash
# The dependent job of a declutter batch on Slurm: merges OUT/shard_0..N-1 into OUT/merged/
# (results.jsonl, batch.json, summary.json) and prints the summary. Submitted by submit.sh with
# --dependency=afterany:<array job>, so it also runs when tasks failed or were cancelled: it then
# lists the missing episodes per shard and exits 7 (resubmit those tasks, then merge again).
# Arguments: DECLUTTER OUT SHARDS.
#SBATCH --job-name=declutter-merge
#SBATCH --cpus-per-task=1
set -uo pipefail
if [ "$#" -ne 3 ]; then
  echo "usage: sbatch merge.sbatch DECLUTTER OUT N" >&2
  exit 2
fi
declutter="$1" out="$2" shards="$3"
dirs=()
absent=0
for ((i = 0; i < shards; i++)); do
  if [ -d "$out/shard_$i" ] && { [ -f "$out/shard_$i/batch.json" ] || [ -f "$out/shard_$i/results.jsonl" ]; }; then
    dirs+=("$out/shard_$i")
  else
    echo "missing: $out/shard_$i: no batch directory (array task $i never ran; resubmit it)"
    absent=1
  fi
done
if [ "${#dirs[@]}" -eq 0 ]; then
  echo "merge: no shard has run" >&2
  exit 7
fi
"$declutter" merge "${dirs[@]}" --out "$out/merged"
rc=$?
if [ "$rc" -eq 0 ] && [ "$absent" -ne 0 ]; then rc=7; fi
echo "merged into $out/merged (exit $rc)"
exit "$rc"
