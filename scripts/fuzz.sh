#!/usr/bin/env bash
# Runs the libFuzzer targets of the text importers (tests/fuzz/) for a fixed time each.
#   scripts/fuzz.sh [--bin DIR] [--seconds N] [--only csv|lvm|uff]
# Seeds: tests/fuzz/corpus/<t>/ plus the peer files in ../shared/data/peers when present.
# Inputs in tests/fuzz/regressions/<t>/ (crashes found earlier) are replayed first.
# A crash leaves crash-* in the working directory (a temporary directory, printed) and exits 1:
# copy it to tests/fuzz/regressions/<t>/ and fix the reader.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="$here/build/bin"
seconds=60
only=""
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    *) echo "usage: $0 [--bin DIR] [--seconds N] [--only csv|lvm|uff]" >&2; exit 2 ;;
  esac
done
peers="$here/../shared/data/peers"
status=0
for t in csv lvm uff; do
  [ -n "$only" ] && [ "$only" != "$t" ] && continue
  exe="$bin/fuzz_$t"
  if [ ! -x "$exe" ]; then
    echo "fuzz.sh: $exe not built (needs clang + libclang-rt-14-dev); skipped"
    continue
  fi
  work="$(mktemp -d /tmp/roughvib-fuzz-$t.XXXXXX)"
  seeds=()
  [ -d "$here/tests/fuzz/corpus/$t" ] && seeds+=("$here/tests/fuzz/corpus/$t")  # git keeps no empty dirs
  case "$t" in
    lvm) [ -d "$peers/ladisk-lvm_read" ] && seeds+=("$peers/ladisk-lvm_read") ;;
    uff) [ -d "$peers/ladisk-pyuff" ] && seeds+=("$peers/ladisk-pyuff") ;;
  esac
  reg="$here/tests/fuzz/regressions/$t"
  mapfile -t regs < <(find "$reg" -maxdepth 1 -type f ! -name '.*' 2>/dev/null | sort)
  if [ ${#regs[@]} -gt 0 ]; then
    echo "fuzz.sh: $t: replaying ${#regs[@]} regression input(s)"
    (cd "$work" && "$exe" "${regs[@]}" >"$work/replay.log" 2>&1) || {
      echo "fuzz.sh: $t: a regression input fails again, see $work/replay.log"; status=1; continue; }
  fi
  echo "fuzz.sh: $t: ${seconds}s in $work"
  if (cd "$work" && "$exe" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=1024 \
        -print_final_stats=1 "$work" "${seeds[@]}" > "$work/log" 2>&1); then
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$work/log" | sed "s/^/fuzz.sh: $t: /"
    rm -rf "$work"
  else
    echo "fuzz.sh: $t: FAILED, see $work/log and $work/crash-*"; tail -30 "$work/log"; status=1
  fi
done
exit $status
