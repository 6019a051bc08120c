#!/usr/bin/env bash
# Builds and runs the libFuzzer targets of the readers (tests/io/fuzz/fuzz_<target>.cpp), each
# for a fixed time: csv lvm uff58 (text readers), tdms mdf (binary readers), wav mat hdf5 (the
# pre-checks of the files libraries read for us).
#   scripts/fuzz.sh [--build DIR] [--no-build] [--seconds N] [--workdir DIR] [TARGET...]
# DIR is a build configured with -DROUGHVIB_BUILD_TESTS=ON and clang with libFuzzer installed
# (default: build/); targets are built there (cmake --build DIR --target fuzz_<target>) unless
# --no-build. All targets when none is named; 60 s each by default.
# Seeds: tests/io/fuzz/corpus/<target>/, the peers' files of the format in ../shared/data/peers
# (and the shipped records for hdf5). Inputs in tests/io/fuzz/regressions/<target>/ are replayed
# first (the unit tests replay them too: FuzzReplay.*). A crash leaves the input as
# WORKDIR/<target>-crash-* and exits 1: fix the reader and commit the input (or, when it grew
# from the peers' GPL/LGPL files, a test that rebuilds it) under regressions/<target>/.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$here/build"
seconds=60
work=""
do_build=1
targets=()
usage="usage: $0 [--build DIR] [--no-build] [--seconds N] [--workdir DIR] [csv|lvm|uff58|tdms|mdf|wav|mat|hdf5 ...]"
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --seconds) seconds="$2"; shift 2 ;;
    --workdir) work="$2"; shift 2 ;;
    csv|lvm|uff58|tdms|mdf|wav|mat|hdf5) targets+=("$1"); shift ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(csv lvm uff58 tdms mdf wav mat hdf5)
shared="${ROUGHVIB_SHARED_DIR:-$here/../shared}"
peers="$shared/data/peers"
fuzz="$here/tests/io/fuzz"
status=0
for t in "${targets[@]}"; do
  exe="$build/bin/fuzz_$t"
  if [ "$do_build" = 1 ] && ! cmake --build "$build" --target "fuzz_$t" >/dev/null 2>&1; then
    echo "fuzz.sh: cannot build fuzz_$t in $build (configured with tests, clang + libclang-rt-14-dev?)"
    status=1
    continue
  fi
  if [ ! -x "$exe" ]; then
    echo "fuzz.sh: $exe not built (needs clang + libclang-rt-14-dev); skipped"
    continue
  fi
  dir="${work:-$(mktemp -d "/tmp/roughvib-fuzz-$t.XXXXXX")}"
  mkdir -p "$dir/corpus-$t"
  corpus="$dir/corpus-$t"
  # Seeds, by format: the committed corpus, and the peers' files (small ones: quick executions).
  seeds=()
  [ -d "$fuzz/corpus/$t" ] && seeds+=("$fuzz/corpus/$t")  # git keeps no empty folders
  seed() { find "$@" -type f -size -200k -exec cp -n {} "$corpus/" \; 2>/dev/null || true; }
  case "$t" in
    lvm) [ -d "$peers/ladisk-lvm_read" ] && seeds+=("$peers/ladisk-lvm_read") ;;
    uff58) [ -d "$peers/ladisk-pyuff" ] && seeds+=("$peers/ladisk-pyuff") ;;
    tdms) seed "$peers" -name '*.tdms' ;;
    mdf) seed "$peers" \( -name '*.mf4' -o -name '*.mdf' \) ;;
    wav) seed "$peers" \( -name '*.wav' -o -name '*.rf64' -o -name '*.w64' \) ;;
    mat) seed "$peers" -name '*.mat' ;;
    hdf5) seed "$here/examples" "$peers" \( -name '*.h5' -o -name '*.hdf5' \) ;;
  esac
  case "$t" in
    csv|lvm|uff58) max_len=65536 rss=1024 ;;
    *) max_len=262144 rss=2048 ;;
  esac
  mapfile -t regs < <(find "$fuzz/regressions/$t" -maxdepth 1 -type f ! -name '.*' ! -name README 2>/dev/null | sort)
  if [ ${#regs[@]} -gt 0 ]; then
    echo "fuzz.sh: $t: replaying ${#regs[@]} regression input(s)"
    (cd "$dir" && "$exe" "${regs[@]}" >"$dir/$t-replay.log" 2>&1) || {
      echo "fuzz.sh: $t: a regression input fails again, see $dir/$t-replay.log"; status=1; continue; }
  fi
  echo "fuzz.sh: $t: ${seconds}s in $dir"
  if (cd "$dir" && "$exe" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 \
        -rss_limit_mb="$rss" -print_final_stats=1 -artifact_prefix="$dir/$t-" \
        "$corpus" "${seeds[@]}" >"$dir/$t.log" 2>&1); then
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$dir/$t.log" | sed "s/^/fuzz.sh: $t: /"
    [ -z "$work" ] && rm -rf "$dir"
  else
    echo "fuzz.sh: $t: FAILED, see $dir/$t.log and $dir/$t-crash-*"; tail -30 "$dir/$t.log"; status=1
  fi
done
exit $status
