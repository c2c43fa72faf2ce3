#!/usr/bin/env bash
# The sanitizer stage of the CI (README "Sanitizers and fuzzing"): builds the suite with clang,
# AddressSanitizer + UndefinedBehaviorSanitizer (-DDECLUTTER_SANITIZE=ON) and the libFuzzer harnesses
# (-DDECLUTTER_FUZZ=ON) in build-asan/, then runs the suite there: every test except the slowest
# end-to-end episodes (label "regression": the golden episodes, and the tests named by
# DECLUTTER_SANITIZE_EXCLUDE), which run in the Release suite only, plus the short fuzz runs (label
# "fuzz": each harness replays its seeds and kept regression inputs, then fuzzes 5 s).
# The Release suite runs it last, as its test "sanitizers" (label "sanitize"); alone:
#
#   bash tools/sanitize.sh               # configure + build build-asan/, run the sanitizer suite
#   bash tools/sanitize.sh --build-only  # only build (e.g. before tools/fuzz.sh)
#   DECLUTTER_SANITIZE_LABELS_EXCLUDE= DECLUTTER_SANITIZE_EXCLUDE= bash tools/sanitize.sh   # everything
#
# A finding stops the test that met it (halt on the first error, no recovery from undefined
# behaviour); the report names the file and line. tools/sanitizers/*.supp hold the suppressions for
# findings inside Debian's libraries, each with its reason.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${DECLUTTER_ASAN_BUILD:-build-asan}
exclude=${DECLUTTER_SANITIZE_LABELS_EXCLUDE-regression|slurm}
# Test names (a ctest -E regex) left to the Release suite: the end-to-end batches and episodes over ROS.
exclude_names=${DECLUTTER_SANITIZE_EXCLUDE-tools:batch: |ros:An episode}
jobs=$(nproc 2>/dev/null || echo 2)
[ "$jobs" -gt 2 ] || jobs=2

for tool in clang clang++; do
  command -v "$tool" >/dev/null || { echo "sanitize.sh: $tool not found (bash tools/setup.sh installs it)" >&2; exit 6; }
done
if [ ! -f "$build/CMakeCache.txt" ]; then
  # -O2 with line tables only: the sanitizers' reports name file and line (all they symbolize), without
  # the full debug information that made compiling and linking the PCL-heavy objects slow.
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -gline-tables-only -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -gline-tables-only -DNDEBUG" \
    -DDECLUTTER_SANITIZE=ON -DDECLUTTER_FUZZ=ON
fi
start=$(date +%s)
cmake --build "$build" -j "$jobs"
echo "sanitize.sh: built $build in $(( $(date +%s) - start )) s"
[ "${1:-}" = "--build-only" ] && exit 0
# Halt on the first finding (ASan's and, compiled in, UBSan's default), leaks included, with the
# suppressions for Debian's libraries.
supp="$root/tools/sanitizers"
# alloc_dealloc_mismatch=0: Debian's PCL 1.13 is built as C++14, where Eigen gives its aligned classes
# (pcl::Supervoxel, ...) an operator new that calls malloc; our C++17 code instantiates the same
# shared_ptr deleters without it (C++17 over-aligned new), and the dynamic linker binds PCL's calls to
# ours, so a supervoxel malloc'ed inside libpcl_segmentation is freed by operator delete (glibc's
# free either way). ASan cannot suppress this check per library; every other check stays on.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:alloc_dealloc_mismatch=0:suppressions=$supp/asan.supp${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
start=$(date +%s)
ctest --test-dir "$build" --output-on-failure -j "$jobs" ${exclude:+-LE "$exclude"} ${exclude_names:+-E "$exclude_names"}
echo "sanitize.sh: sanitizer suite (all but labels '$exclude' and tests '$exclude_names') passed in $(( $(date +%s) - start )) s"
