#!/usr/bin/env bash
# Installs everything, builds, and runs the whole test suite, then the sanitizer job (what CI runs).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
scripts/sanitize.sh  # ASan + UBSan on the whole suite, and a short fuzz run
