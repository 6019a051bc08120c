#!/usr/bin/env bash
# Installs, builds and runs the whole test suite through ctest. The output ends with ctest's
# summary; the exit code is ctest's.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$top/scripts/build.sh" test
cd "$top"
exec ctest --test-dir build --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" --timeout 900
