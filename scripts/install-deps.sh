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
  libcpp-httplib-dev  # pushgrasp serve's HTTP server
  nodejs npm  # the workbench's real-browser test (tests/browser/, puppeteer-core on the system chromium)
  clang-14 libfuzzer-14-dev libclang-rt-14-dev  # the sanitizer job and the fuzz harnesses (scripts/sanitize.sh)
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module (python/) and its tests
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && continue
  [ "$p" = npm ] && command -v npm >/dev/null && continue  # bundled with NodeSource's nodejs, which conflicts with Debian's npm
  missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed" >&2
else
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "install-deps: installing ${missing[*]}" >&2
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi

# The browser test's DevTools client, pinned by tests/browser/package-lock.json; no browser download
# (it drives /usr/bin/chromium). Only when the lock file changed since the last install.
browser="$(dirname "$0")/../tests/browser"
if ! cmp -s "$browser/package-lock.json" "$browser/node_modules/.installed-lock.json" 2>/dev/null; then
  echo "install-deps: npm ci in tests/browser" >&2
  (cd "$browser" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund && cp package-lock.json node_modules/.installed-lock.json)
fi
