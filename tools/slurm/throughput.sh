#!/usr/bin/env bash
# Episodes per hour of one batch run locally with --jobs J and as a Slurm array on the local
# one-node cluster (tools/slurm/local-cluster.sh), on the same seeds, one after the other.
#
#   tools/slurm/throughput.sh [--count K] [--tasks T] [--jobs J] [--out DIR] -- [batch options]
#
# Defaults: K = 8 episodes, T = 4 array tasks of 1 CPU, J = nproc; batch options default to
# --objects 3..6 --seed 1000. The Slurm figure is from submission to the end of the merge job, so it
# includes scheduling, the per-task start-up and the merge. Run it under `nice` on a shared machine.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
count=8 tasks=4 jobs="$(nproc)" out="${TMPDIR:-/tmp}/declutter-throughput"
while [ "$#" -gt 0 ]; do
  case "$1" in
    --count) count="$2"; shift 2 ;;
    --tasks) tasks="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --) shift; break ;;
    *) echo "throughput.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
opts=("$@")
[ "${#opts[@]}" -gt 0 ] || opts=(--objects 3..6 --seed 1000)
declutter="$here/../../build/declutter"
rm -rf "$out"
mkdir -p "$out"
t0=$(date +%s.%N)
"$declutter" batch --count "$count" "${opts[@]}" --jobs "$jobs" --out "$out/local" > "$out/local.log" 2>&1 || true
t1=$(date +%s.%N)
export DECLUTTER_SLURM_DIR="$out/cluster"
eval "$("$here/local-cluster.sh" start)"
trap '"$here/local-cluster.sh" stop' EXIT
t2=$(date +%s.%N)
"$here/submit.sh" --tasks "$tasks" --out "$out/slurm" -- --count "$count" "${opts[@]}" > "$out/submit.log"
for _ in $(seq 1 7200); do [ -z "$(squeue -h -o %i)" ] && break; sleep 0.5; done
t3=$(date +%s.%N)
python3 - "$count" "$t0" "$t1" "$t2" "$t3" "$jobs" "$tasks" "$out" "$(nproc)" << 'PY'
import json, sys
n, t0, t1, t2, t3 = int(sys.argv[1]), *map(float, sys.argv[2:6])
jobs, tasks, out, cpus = sys.argv[6], sys.argv[7], sys.argv[8], int(sys.argv[9])
def times(path):  # seed -> wall time of its episode's process
    return {r["seed"]: r.get("process_wall_time_s", 0) for r in map(json.loads, filter(str.strip, open(path)))}
tl, ts = times(f"{out}/local/results.jsonl"), times(f"{out}/slurm/merged/results.jsonl")
local, slurm = t1 - t0, t3 - t2
bl, bs = sum(tl.values()), sum(ts.values())  # the episodes' summed busy time
el, es = bl / (cpus * local), bs / (cpus * slurm)
print(f"local --jobs {jobs}: {n} episodes in {local:.1f} s = {3600 * n / local:.1f} episodes/hour; "
      f"episode processes {bl:.0f} s, {100 * el:.0f} % of {cpus} CPUs")
print(f"slurm, {tasks} tasks: {n} episodes in {slurm:.1f} s = {3600 * n / slurm:.1f} episodes/hour (submission to merged); "
      f"episode processes {bs:.0f} s, {100 * es:.0f} % of {cpus} CPUs")
print(f"slurm overhead: {100 * (slurm - local) / local:+.1f} % in wall time; "
      f"{100 * (1 - es / el):+.1f} % in CPU use (load-independent: busy time / (CPUs x wall))")
# The same seed's episode took this much longer through Slurm: not Slurm's doing (its daemons use a
# fraction of a percent of a CPU) but the episodes' spread from one run to the next (the machine's
# other load, among others); where it is far from 1, the wall-time figure measures that spread and the
# CPU-use figure is the one to read.
ratios = sorted(ts[s] / tl[s] for s in tl if s in ts and tl[s] > 0)
if ratios:
    q = lambda f: ratios[min(len(ratios) - 1, int(f * len(ratios)))]
    print(f"episode time through slurm / locally, same seed: median {q(0.5):.3f} (quartiles {q(0.25):.3f}, {q(0.75):.3f}; "
          f"{len(ratios)} seeds)")
PY
"$declutter" merge --compare "$out/local" "$out/slurm/merged" | sed -n '1,4p'
