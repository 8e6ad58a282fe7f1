#!/usr/bin/env bash
# Every C++ source and header of the repository is as .clang-format lays it out (the
# formatting rule is checked, not only written down). scripts/setup.sh --test installs
# clang-format.
#   format_test.sh SOURCE_DIR
set -euo pipefail
src=$1
command -v clang-format >/dev/null || { echo "FAIL: clang-format not found"; exit 1; }
cd "$src"
mapfile -d '' files < <(find api bench core fuzz server storage tests -type f \( -name '*.cc' -o -name '*.h' \) -print0)
checked=${#files[@]}
[ "$checked" -gt 50 ] || { echo "FAIL: only $checked files found under $src"; exit 1; }
# One clang-format for all the files (a process a file took 25 s, and over 120 s on a
# loaded machine): each file that differs is named in a diagnostic of its own.
status=0
out=$(printf '%s\0' "${files[@]}" | xargs -0 clang-format --style=file --dry-run -Werror 2>&1) ||
  status=$?
mapfile -t bad < <(printf '%s\n' "$out" |
  sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' | sort -u)
if [ "${#bad[@]}" -gt 0 ]; then
  echo "FAIL: ${#bad[@]} of $checked files differ from .clang-format (run clang-format -i on them):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
# Failing without naming a file: clang-format itself went wrong (a file it cannot read).
[ "$status" -eq 0 ] || { echo "FAIL: clang-format exited with $status:"; printf '%s\n' "$out"; exit 1; }
echo "ok: $checked files as .clang-format lays them out"
