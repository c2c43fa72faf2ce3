#!/usr/bin/env bash
# Records K depth-path episodes and replays each one while two CPU-bound processes load the machine;
# prints how many reproduced exactly (issue 16: segmentation is a function of the frame alone, so
# every replay must match, whatever else the machine runs).
#
#   bash tools/replay_under_load.sh [K=100] [OBJECTS=3..5] [SEED=0] [OUT=replay_under_load] [JOBS=2]
#
# Needs build/declutter (bash tools/setup.sh; DECLUTTER_BIN=PATH for another build). Replays run
# JOBS at a time. Everything runs under `timeout`; the load processes are stopped on exit.
set -euo pipefail
cd "$(dirname "$0")/.."
count=${1:-100}
objects=${2:-3..5}
seed=${3:-0}
out=${4:-replay_under_load}
jobs=${5:-2}
bin=${DECLUTTER_BIN:-build/declutter}
[ -x "$bin" ] || { echo "replay_under_load: $bin not built (bash tools/setup.sh)" >&2; exit 2; }

load_pids=()
stop_load() { for p in "${load_pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap stop_load EXIT
for _ in 1 2; do
  timeout 7200 sh -c 'while :; do :; done' &
  load_pids+=("$!")
done
echo "replay_under_load: 2 CPU-bound load processes (${load_pids[*]}); recording $count episodes of $objects objects, seeds $seed.."

rm -rf "$out"
timeout 7200 "$bin" batch --count "$count" --objects "$objects" --seed "$seed" --jobs "$jobs" --out "$out" > "$out.batch.log" 2>&1 || true
# One replay per episode, JOBS at a time; each prints one line: OK, DIVERGED or FAILED.
ls "$out"/episodes/seed_*/episode.json 2>/dev/null | timeout 7200 xargs -P "$jobs" -I{} sh -c '
  r=$(timeout 900 "$0" replay "$1" --out "$(dirname "$1")/replay" 2>&1); code=$?
  if [ $code -eq 0 ]; then echo "OK $1"; elif [ $code -eq 7 ]; then echo "DIVERGED $1: $(echo "$r" | head -3 | tr "\n" " ")";
  else echo "FAILED $1 (exit $code): $(echo "$r" | tail -2 | tr "\n" " ")"; fi' "$bin" {} > "$out.replays.log" || true
grep -v '^OK ' "$out.replays.log" || true
reproduced=$(grep -c '^OK ' "$out.replays.log" || true)
diverged=$(grep -c '^DIVERGED ' "$out.replays.log" || true)
failed=$(grep -c '^FAILED ' "$out.replays.log" || true)
total=$((reproduced + diverged + failed))
echo "replay_under_load: reproduced exactly $reproduced of $total episodes ($diverged diverged, $failed failed to replay); recorded $total of $count"
[ "$reproduced" -eq "$count" ]
