#!/usr/bin/env bash
# Quick start: installs everything, builds, and runs the main job on the bundled default part.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
# The main job: the best grasp of the bundled tape dispenser, with plan.json and report.html.
build/bin/pushgrasp plan configs/default.yaml --out out/plan "$@"
