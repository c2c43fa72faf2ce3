#!/usr/bin/env bash
# Runs declutter's libFuzzer harnesses (fuzz/*_fuzz.cc; README "Sanitizers and fuzzing").
#
#   bash tools/fuzz.sh HARNESS|all SECONDS     fuzz each harness for SECONDS (one after the other)
#   bash tools/fuzz.sh list                    the harnesses
#
# The harnesses are built by tools/sanitize.sh (build-asan/, clang, ASan + UBSan + libFuzzer); set
# DECLUTTER_FUZZ_BUILD to use another build folder. Each run first replays the seed corpus (files of
# the repository: scenes/, models/, planning/domains/, fuzz/seeds/HARNESS/) and the kept regression
# inputs (fuzz/regressions/HARNESS/: every crash, hang or leak found so far, fixed), then mutates.
# New interesting inputs go to BUILD/fuzz/corpus/HARNESS (kept between runs); a crash, a hang (an
# input taking over 10 s), a leak or a memory blow-up (over 2 GiB) writes the input to
# BUILD/fuzz/artifacts/HARNESS/ and fails the run. Exit code: 0 nothing found, 1 a finding,
# 2 bad arguments, 6 the harnesses are not built.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${DECLUTTER_FUZZ_BUILD:-$root/build-asan}
all=(scene configs pddl plan frame ros_messages)

usage() { echo "usage: bash tools/fuzz.sh HARNESS|all SECONDS   (harnesses: ${all[*]})" >&2; exit 2; }
[ "${1:-}" = "list" ] && { printf '%s\n' "${all[@]}"; exit 0; }
[ $# -eq 2 ] || usage
[[ "$2" =~ ^[0-9]+$ ]] && [ "$2" -gt 0 ] || { echo "fuzz.sh: SECONDS must be a positive integer, got '$2'" >&2; exit 2; }
seconds=$2
if [ "$1" = "all" ]; then
  harnesses=()
  for h in "${all[@]}"; do [ -x "$build/fuzz/fuzz_$h" ] && harnesses+=("$h"); done
else
  [[ " ${all[*]} " == *" $1 "* ]] || { echo "fuzz.sh: unknown harness '$1' (harnesses: ${all[*]})" >&2; exit 2; }
  harnesses=("$1")
fi

# The seed files of a harness, from the repository.
seeds_of() {
  case "$1" in
    scene) ls scenes/*.json scenes/regression/*.json ;;
    configs) ls models/world.json models/gripper.json control/ros/wam_ros.json fuzz/seeds/configs/* ;;
    pddl) ls planning/domains/*.pddl fuzz/seeds/pddl/* ;;
    plan) ls fuzz/seeds/plan/* ;;
    frame) ls fuzz/seeds/frame/* ;;
    ros_messages) ls fuzz/seeds/ros_messages/* 2>/dev/null || true ;;
  esac
}
max_len_of() {
  case "$1" in
    plan | ros_messages) echo 4096 ;;
    *) echo 16384 ;;
  esac
}

status=0
for h in "${harnesses[@]}"; do
  bin="$build/fuzz/fuzz_$h"
  if [ ! -x "$bin" ]; then
    echo "fuzz.sh: $bin is not built (bash tools/sanitize.sh --build-only builds the harnesses)" >&2
    exit 6
  fi
  corpus="$build/fuzz/corpus/$h" seeds="$build/fuzz/seeds/$h" artifacts="$build/fuzz/artifacts/$h"
  mkdir -p "$corpus" "$artifacts"
  rm -rf "$seeds" && mkdir -p "$seeds"
  for f in $(seeds_of "$h"); do cp "$f" "$seeds/$(echo "$f" | tr / _)"; done
  dirs=("$corpus" "$seeds")
  [ -d "fuzz/regressions/$h" ] && dirs+=("fuzz/regressions/$h")
  log="$build/fuzz/$h.log"
  echo "fuzz.sh: $h for ${seconds} s (log $log)"
  set +e
  # Scratch files of the harnesses (path loaders) go to a private folder, removed afterwards.
  scratch=$(mktemp -d)
  TMPDIR="$scratch" "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$(max_len_of "$h")" \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "${dirs[@]}" >"$log" 2>&1
  rc=$?
  set -e
  rm -rf "$scratch"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
  if [ "$rc" -ne 0 ]; then
    echo "fuzz.sh: $h: FINDING (exit $rc) after ${runs:-?} executions; the input is in $artifacts/:" >&2
    grep -E 'ERROR|SUMMARY|fuzz: |Test unit written|==[0-9]+==' "$log" | head -20 >&2 || true
    status=1
  else
    echo "fuzz.sh: $h: ${runs:-?} executions, $cov, corpus $(ls "$corpus" | wc -l) inputs, no finding"
  fi
done
exit $status
