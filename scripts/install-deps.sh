#!/usr/bin/env bash
# Installs the Debian 12 packages pushgrasp needs to build, test and benchmark. Idempotent: installs
# only what is missing. Run as root (or with sudo available).
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libbox2d-dev libeigen3-dev libnlopt-cxx-dev libtbb-dev libyaml-cpp-dev libcgal-dev libboost-dev
  libcli11-dev nlohmann-json3-dev libcairo2-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  libdxflib-dev libsvgpp-dev libxml2-dev  # io/: DXF and SVG parts
  chromium  # the plan report test loads report.html in headless Chromium
  clang-14 libfuzzer-14-dev libclang-rt-14-dev  # the sanitizer job and the fuzz harnesses (scripts/sanitize.sh)
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module (python/) and its tests
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed" >&2
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install-deps: installing ${missing[*]}" >&2
$sudo apt-get update
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
