#!/usr/bin/env bash
# Quick start: installs everything, builds, and runs the main job on the bundled default part.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
# 10,000 samples: the paper's headline experiment (317 s there).
build/bin/pushgrasp evaluate configs/default.yaml --samples 10000 "$@"
