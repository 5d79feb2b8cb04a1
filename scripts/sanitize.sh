#!/usr/bin/env bash
# The sanitizer job: builds with clang, AddressSanitizer + UndefinedBehaviorSanitizer and the libFuzzer
# harnesses into build-asan/, runs the test suite there (in CI without the planning-level tests; see
# below), then each harness for FUZZ_SECONDS
# (default 15) on its corpus in fuzz/corpus/<harness>/. Any sanitizer report or fuzzer crash fails it.
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds="${FUZZ_SECONDS:-15}"

CC=clang-14 CXX=clang++-14 cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPUSHGRASP_SANITIZE=ON -DPUSHGRASP_FUZZ=ON -DPUSHGRASP_BUILD_BENCH=OFF
cmake --build build-asan -j "$(nproc)"

# fontconfig (through cairo's text) and Open MPI keep their caches and runtime until exit on purpose:
# LeakSanitizer reports them. fuzz/lsan.supp suppresses exactly those libraries; every other leak fails.
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The planning-level tests (plan, refine, tradeoff, mpirun) simulate tens of thousands of push-grasps
# each and run 5-20x slower under the sanitizers, beyond CI's time budget: CI leaves them out (the
# simulator, geometry, input and output tests that exercise the same code stay in). The bandit's own
# tests (Planner*, on Bernoulli arms, no simulation) stay in: 2 minutes summed on a machine at load 15.
# SANITIZE_ALL=1 runs every test.
heavy='^(Mpi|PlanTest\.|PlanCliTest\.|Refine|Tradeoff)'
if [ "${SANITIZE_ALL:-0}" = 1 ]; then heavy='^$'; fi
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -E "^Mpi\\.|$heavy"
if [ "${SANITIZE_ALL:-0}" = 1 ]; then
  # Open MPI's plugins are dlopen'ed and closed again, so their exit-time leaks have no module name
  # that a suppression could match: the mpirun tests run with leak detection off (addresses checked).
  ASAN_OPTIONS="detect_leaks=0:abort_on_error=0" ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -R '^Mpi\.'
fi


for harness in fuzz_scenario fuzz_polygon fuzz_candidates_csv fuzz_simulate; do
  corpus="fuzz/corpus/${harness#fuzz_}"
  work="$(mktemp -d)"  # new inputs go here; the repository's corpus stays as it is
  echo "sanitize: fuzzing $harness for ${fuzz_seconds}s" >&2
  "build-asan/bin/$harness" -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=4096 -print_final_stats=1 "$work" "$corpus" 2>&1 | tail -n 12
  rm -rf "$work"
done
