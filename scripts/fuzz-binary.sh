#!/usr/bin/env bash
# Fuzzes the binary-format code we wrote with libFuzzer (Debian clang), each target for a fixed
# time, seeded with the peers' files, the shipped records and the committed regression inputs:
# the TDMS and MDF parsers, the WAV pre-check (RIFF walk, wide-PCM decoder), the MAT pre-check
# (v4/v5 elements, zlib streams, v7.3 global heaps) and the HDF5 pre-check (global heaps).
#   scripts/fuzz-binary.sh [SECONDS_PER_TARGET=60] [WORKDIR=/tmp/roughvib-fuzz-binary] [TARGET...]
# Exit status 1 when a target crashes; the input is left as WORKDIR/<target>-crash-*. Fix the
# bug and keep a regression test: a synthetic input in tests/io/fuzz_regressions/<format>/ or a
# test that builds it (crash inputs grown from the peers' GPL/LGPL files must not be committed).
set -euo pipefail
seconds="${1:-60}"
work="${2:-/tmp/roughvib-fuzz-binary}"
shift $(( $# > 2 ? 2 : $# ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(tdms mdf wav mat hdf5)
root="$(cd "$(dirname "$0")/.." && pwd)"
shared="${ROUGHVIB_SHARED_DIR:-$root/../shared}"
cxx="${CLANGXX:-clang++}"
command -v "$cxx" >/dev/null || { echo "fuzz-binary: $cxx not found (apt-get install clang)"; exit 2; }
mkdir -p "$work"

common=("$root/src/io/formats/binary_common.cpp" "$root/src/io/internal/text.cpp" "$root/src/io/internal/timebase.cpp"
        "$root/src/io/internal/time_names.cpp" "$root/src/io/units.cpp" "$root/src/io/options.cpp" "$root/src/io/source.cpp" "$root/src/io/metadata.cpp" "$root/src/io/record.cpp"
        "$root/src/common/format.cpp")
flags=(-std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$root/src" -DNDEBUG)

status=0
for target in "${targets[@]}"; do
  exe="$work/${target}_fuzz"
  case $target in
    tdms|mdf) sources=("$root/src/io/formats/${target}.cpp") ;;
    wav) sources=("$root/src/io/formats/wav_check.cpp") ;;
    mat) sources=("$root/src/io/formats/mat_check.cpp" "$root/src/io/internal/hdf5_precheck.cpp") ;;
    hdf5) sources=("$root/src/io/internal/hdf5_precheck.cpp") ;;
    *) echo "fuzz-binary: unknown target $target (tdms mdf wav mat hdf5)"; exit 2 ;;
  esac
  echo "fuzz-binary: building $exe"
  "$cxx" "${flags[@]}" "$root/tests/io/fuzz/${target}_fuzz.cpp" "${sources[@]}" "${common[@]}" -lz -o "$exe"
  corpus="$work/corpus-$target"
  mkdir -p "$corpus"
  seed() { find "$@" -size -200k -exec cp -n {} "$corpus/" \; 2>/dev/null || true; }
  case $target in
    tdms) seed "$shared/data/peers" -name '*.tdms' ;;
    mdf) seed "$shared/data/peers" \( -name '*.mf4' -o -name '*.mdf' \) ;;
    wav) seed "$shared/data/peers" \( -name '*.wav' -o -name '*.rf64' -o -name '*.w64' \) ;;
    mat) seed "$shared/data/peers" -name '*.mat' ;;
    hdf5) seed "$root/examples" "$shared/data/peers" \( -name '*.h5' -o -name '*.hdf5' \) ;;
  esac
  cp -n "$root/tests/io/fuzz_regressions/$target/"* "$corpus/" 2>/dev/null || true
  echo "fuzz-binary: running $target for ${seconds}s ($(ls "$corpus" | wc -l) seeds)"
  if ! "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=262144 \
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
