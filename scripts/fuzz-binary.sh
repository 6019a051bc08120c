#!/usr/bin/env bash
# Fuzzes the binary-format parsers (TDMS, MDF) with libFuzzer (Debian clang), each for a fixed
# time, seeded with the peers' files and the committed regression inputs.
#   scripts/fuzz-binary.sh [SECONDS_PER_TARGET=60] [WORKDIR=/tmp/roughvib-fuzz-binary]
# Exit status 1 when a target crashes; the input is left as WORKDIR/<target>-crash-*. Fix the
# bug and keep a regression test: a synthetic input in tests/io/fuzz_regressions/<format>/ or a
# test that builds it (crash inputs grown from the peers' GPL/LGPL files must not be committed).
set -euo pipefail
seconds="${1:-60}"
work="${2:-/tmp/roughvib-fuzz-binary}"
root="$(cd "$(dirname "$0")/.." && pwd)"
shared="${ROUGHVIB_SHARED_DIR:-$root/../shared}"
cxx="${CLANGXX:-clang++}"
command -v "$cxx" >/dev/null || { echo "fuzz-binary: $cxx not found (apt-get install clang)"; exit 2; }
mkdir -p "$work"

common=("$root/src/io/formats/binary_common.cpp")
flags=(-std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$root/src" -DNDEBUG)

status=0
for target in tdms mdf; do
  exe="$work/${target}_fuzz"
  echo "fuzz-binary: building $exe"
  "$cxx" "${flags[@]}" "$root/tests/io/fuzz/${target}_fuzz.cpp" "$root/src/io/formats/${target}.cpp" \
    "${common[@]}" -lz -o "$exe"
  corpus="$work/corpus-$target"
  mkdir -p "$corpus"
  case $target in
    tdms) find "$shared/data/peers" -name '*.tdms' -size -200k -exec cp -n {} "$corpus/" \; 2>/dev/null || true ;;
    mdf) find "$shared/data/peers" \( -name '*.mf4' -o -name '*.mdf' \) -size -200k -exec cp -n {} "$corpus/" \; 2>/dev/null || true ;;
  esac
  cp -n "$root/tests/io/fuzz_regressions/$target/"* "$corpus/" 2>/dev/null || true
  echo "fuzz-binary: running $target for ${seconds}s ($(ls "$corpus" | wc -l) seeds)"
  if ! "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -artifact_prefix="$work/$target-" "$corpus" >"$work/$target.log" 2>&1; then
    echo "fuzz-binary: $target FAILED; see $work/$target.log and $work/$target-*"
    tail -30 "$work/$target.log"
    status=1
  else
    grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units" "$work/$target.log" | tail -1 || true
    echo "fuzz-binary: $target ok"
  fi
done
exit $status
