#!/usr/bin/env bash
# Installs the Debian packages (if missing), configures and builds roughvib into build/.
#   scripts/build.sh run  [extra cmake configure arguments]   `roughvib` only (scripts/roughvib)
#   scripts/build.sh test [extra cmake configure arguments]   every target: tests, benchmarks,
#                                                              fuzzers, MPI sweeps (scripts/test.sh)
# A build made for `run` is extended by `test` without compiling again what it already built:
# the same build/ folder, the same flags for the shared libraries.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$top"
set_name="${1:-test}"
shift || true
case "$set_name" in
  run) options=(-DROUGHVIB_BUILD_TESTS=OFF -DROUGHVIB_BUILD_BENCH=OFF); target=(--target roughvib) ;;
  test) options=(-DROUGHVIB_BUILD_TESTS=ON -DROUGHVIB_BUILD_BENCH=ON -DROUGHVIB_WITH_MPI=ON); target=() ;;
  *) echo "usage: $0 run|test [cmake arguments]" >&2; exit 2 ;;
esac
bash scripts/install-deps.sh "$set_name"
# Configure when there is no build yet, or when this set needs options the cache lacks (a
# `run` build keeps the test targets a `test` build configured: nothing is lost by going back).
need_configure=0
if [ ! -f build/CMakeCache.txt ]; then
  need_configure=1
elif [ "$set_name" = test ]; then
  for o in "${options[@]}"; do
    key="${o#-D}"
    grep -q "^${key%%=*}:[A-Z]*=${key#*=}\$" build/CMakeCache.txt || need_configure=1
  done
fi
[ $# -gt 0 ] && need_configure=1
if [ "$need_configure" = 1 ]; then
  args=()
  if [ ! -f build/CMakeCache.txt ]; then
    # Ninja where installed (the run set installs it): it compiles a module's sources while the
    # modules below it are still being built, where make waits for each library. `roughvib` on
    # 2 cores: 198 s with Ninja; with make 287-345 s in runs that had other load (README).
    generator=()
    command -v ninja >/dev/null && generator=(-G Ninja)
    args=("${generator[@]}" -DCMAKE_BUILD_TYPE=Release "${options[@]}")
  elif [ "$set_name" = test ]; then
    args=("${options[@]}")
  fi  # `run` on an existing build keeps its options: roughvib is a target of either
  cmake -S . -B build "${args[@]}" "$@" >build-configure.log 2>&1 ||
    { cat build-configure.log; exit 1; }
  rm -f build-configure.log
fi
jobs="$(nproc 2>/dev/null || echo 2)"
echo "build ($set_name): compiling (log in build/build.log)"
start=$(date +%s)
if ! cmake --build build -j"$jobs" "${target[@]}" >build/build.log 2>&1; then
  grep -E "error|Error" -A5 build/build.log | head -80
  echo "build ($set_name): FAILED, see build/build.log"
  exit 1
fi
echo "build ($set_name): done in $(( $(date +%s) - start )) s, build/bin/roughvib"
