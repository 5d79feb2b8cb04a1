#!/usr/bin/env bash
# The sanitizer job: builds with clang, AddressSanitizer + UndefinedBehaviorSanitizer and the libFuzzer
# harnesses into build-asan/, runs the whole test suite there, then each harness for FUZZ_SECONDS
# (default 15) on its corpus in fuzz/corpus/<harness>/. Any sanitizer report or fuzzer crash fails it.
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds="${FUZZ_SECONDS:-15}"
# A fixed seed: the same build mutates the same inputs in the same order, so a run that finds a crash
# finds it again (FUZZ_SEED=0 lets libFuzzer pick one). A crashing input is kept in build-asan/fuzz-artifacts/.
fuzz_seed="${FUZZ_SEED:-1}"

CC=clang-14 CXX=clang++-14 cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPUSHGRASP_SANITIZE=ON -DPUSHGRASP_FUZZ=ON -DPUSHGRASP_BUILD_BENCH=OFF
cmake --build build-asan -j "$(nproc)"

# fontconfig (through cairo's text) and Open MPI keep their caches and runtime until exit on purpose:
# LeakSanitizer reports them. fuzz/lsan.supp suppresses exactly those libraries; every other leak fails.
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0"
# quarantine_size_mb=32 (ASan's default is 256): a freed block stays poisoned until 32 MB more have
# been freed, so a use after free is still caught within a simulation and for the ~300 simulations
# after it (each allocates and frees ~0.1 MB, mostly Box2D's world); only a use of memory freed longer
# ago goes unnoticed. The default cycles the simulations through 256 MB of fresh pages: 1.7x the CPU
# time and 400 MB per test process (measurements in fuzz/README.md).
asan="abort_on_error=0:quarantine_size_mb=32"
export ASAN_OPTIONS="detect_leaks=1:$asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -E '^Mpi'
# Open MPI's plugins are dlopen'ed and closed again, so their exit-time leaks have no module name
# that a suppression could match: the mpirun tests run with leak detection off (addresses checked).
ASAN_OPTIONS="detect_leaks=0:$asan" ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -R '^Mpi'


for harness in fuzz_scenario fuzz_polygon fuzz_candidates_csv fuzz_simulate fuzz_dxf fuzz_svg fuzz_part; do
  corpus="fuzz/corpus/${harness#fuzz_}"
  work="$(mktemp -d)"  # new inputs go here; the repository's corpus stays as it is
  echo "sanitize: fuzzing $harness for ${fuzz_seconds}s" >&2
  mkdir -p build-asan/fuzz-artifacts
  "build-asan/bin/$harness" -seed="$fuzz_seed" -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="build-asan/fuzz-artifacts/$harness-" -max_len=4096 -print_final_stats=1 "$work" "$corpus" 2>&1 | tail -n 12
  rm -rf "$work"
done
