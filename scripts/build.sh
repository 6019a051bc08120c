#!/usr/bin/env bash
# Installs the Debian packages (if missing), configures and builds roughvib into build/.
# Usage: scripts/build.sh [extra cmake configure arguments]
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$top"
bash scripts/install-deps.sh
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >build-configure.log 2>&1 ||
    { cat build-configure.log; exit 1; }
  rm -f build-configure.log
fi
jobs="$(nproc 2>/dev/null || echo 2)"
echo "build: compiling (log in build/build.log)"
if ! cmake --build build -j"$jobs" >build/build.log 2>&1; then
  grep -E "error|Error" -A5 build/build.log | head -80
  echo "build: FAILED, see build/build.log"
  exit 1
fi
echo "build: done, build/bin/roughvib"
