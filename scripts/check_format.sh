#!/usr/bin/env bash
# The repository's .clang-format holds for every C and C++ file under src/, tests/ and bench/
# (ctest: repo.format). Prints each file clang-format would change, with its first changed lines,
# and exits 1 if there is any. Fix with: clang-format -i FILE (or scripts/check_format.sh --fix).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cf="$(command -v clang-format-14 || command -v clang-format || true)"
if [ -z "$cf" ]; then
  echo "clang-format not found: scripts/install-deps.sh test installs it" >&2
  exit 1
fi
mapfile -t files < <(find src tests bench \( -name '*.h' -o -name '*.hpp' -o -name '*.cpp' -o -name '*.c' \) \
                       -not -path '*/corpus/*' -not -path '*/regressions/*' | sort)
if [ "${1:-}" = --fix ]; then
  "$cf" -i "${files[@]}"
  exit 0
fi
# One clang-format for every file (about 5 s); file by file only to say which when it fails.
if "$cf" --dry-run -Werror "${files[@]}" >/dev/null 2>&1; then
  echo "${#files[@]} files checked, all formatted"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! "$cf" --dry-run -Werror "$f" >/dev/null 2>&1; then
    bad=$((bad + 1))
    echo "$f: not formatted by .clang-format ($("$cf" --version | head -1)):"
    diff <("$cf" "$f") "$f" | head -8 | sed 's/^/  /'
  fi
done
echo "${#files[@]} files checked, $bad not formatted"
[ "$bad" -eq 0 ]
