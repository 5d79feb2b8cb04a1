#!/usr/bin/env bash
# A bare python3 first on the PATH (a venv without NumPy, as pyenv, conda or venv interpreters often
# are): configuring pushgrasp must fall back to /usr/bin/python3, say so in one status line, and keep
# the module on when configured again (no computed OFF cached); an explicit OFF wins.
# Usage: interpreter_fallback.sh SOURCE_DIR WORK_DIR. Configures only (no build).
set -euo pipefail
source_dir="$1" work="$2"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "interpreter_fallback: $*" >&2; exit 1; }

# The bare interpreter: a venv (it has the headers, through its base, but not the system's NumPy), or
# where the venv module is missing a python3 that runs the system's isolated, without site-packages.
bare="$work/bare/bin"
if ! /usr/bin/python3 -m venv --without-pip "$work/bare" >/dev/null 2>&1; then
  mkdir -p "$bare"
  printf '#!/bin/sh\nexec /usr/bin/python3 -I -S "$@"\n' > "$bare/python3"
  chmod +x "$bare/python3"
fi
if PATH="$bare:$PATH" python3 -c "import numpy" 2>/dev/null; then fail "$bare/python3 imports NumPy: not bare"; fi

configure() {  # the cmake arguments beyond the folders; prints cmake's output
  env -u VIRTUAL_ENV -u CONDA_PREFIX -u PYENV_VERSION PATH="$bare:$PATH" \
    cmake -S "$source_dir" -B "$work/build" -DPUSHGRASP_BUILD_TESTS=OFF -DPUSHGRASP_BUILD_BENCH=OFF \
    -DPUSHGRASP_BUILD_EXAMPLES=OFF "$@" 2>&1 || { echo "cmake failed" >&2; return 1; }
}
expect_on() {  # cmake's output
  grep -q -- "-- Python module: on, with /usr/bin/python3 " <<< "$1" ||
    fail "expected the module on with /usr/bin/python3; cmake said: $(grep 'Python module' <<< "$1")"
  [ -f "$work/build/python/Makefile" ] || [ -f "$work/build/build.ninja" ] || fail "python/ was not configured"
  grep -q "^_Python3_EXECUTABLE:INTERNAL=/usr/bin/python3$" "$work/build/CMakeCache.txt" ||
    fail "the cache does not hold /usr/bin/python3: $(grep '^_Python3_EXECUTABLE' "$work/build/CMakeCache.txt")"
}

first="$(configure)"
expect_on "$first"
grep -q -- "-- Python module: on, .*the python3 found first: $work/bare/bin/python3[.0-9]* has no NumPy" <<< "$first" ||
  fail "the status line does not name the bare interpreter: $(grep 'Python module' <<< "$first")"
[ "$(grep -c -- '-- Python module:' <<< "$first")" = 1 ] || fail "expected one status line"

off="$(configure -DPUSHGRASP_BUILD_PYTHON=OFF)"
grep -q -- "-- Python module: off (PUSHGRASP_BUILD_PYTHON=OFF)" <<< "$off" || fail "an explicit OFF did not win"
rm -f "$work/build/python/Makefile" "$work/build/build.ninja"  # left by the runs before: AUTO must write them anew

expect_on "$(configure -DPUSHGRASP_BUILD_PYTHON=AUTO)"  # decided anew in the same folder
echo "interpreter_fallback: ok"
