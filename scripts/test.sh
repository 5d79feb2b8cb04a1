#!/usr/bin/env bash
# Installs everything, builds, and runs the whole test suite, then the sanitizer job (what CI runs).
set -euo pipefail
cd "$(dirname "$0")/.."
# install-deps.sh installed the Python module's packages: without the module its tests would not run,
# so a configure that cannot build it fails here, saying why (CMakeLists.txt's "Python module:" line).
scripts/build.sh -DPUSHGRASP_BUILD_PYTHON=ON
ctest --test-dir build --output-on-failure -j "$(nproc)"
scripts/sanitize.sh  # ASan + UBSan on the whole suite, and a short fuzz run
