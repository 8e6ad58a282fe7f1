#!/usr/bin/env bash
# Every C++ source and header of the repository is as .clang-format lays it out (the
# formatting rule is checked, not only written down). scripts/setup.sh --test installs
# clang-format.
#   format_test.sh SOURCE_DIR
set -euo pipefail
src=$1
command -v clang-format >/dev/null || { echo "FAIL: clang-format not found"; exit 1; }
cd "$src"
bad=()
checked=0
while IFS= read -r -d '' f; do
  checked=$((checked + 1))
  clang-format --style=file --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(find api bench core fuzz server storage tests -type f \( -name '*.cc' -o -name '*.h' \) -print0)
[ "$checked" -gt 50 ] || { echo "FAIL: only $checked files found under $src"; exit 1; }
if [ "${#bad[@]}" -gt 0 ]; then
  echo "FAIL: ${#bad[@]} of $checked files differ from .clang-format (run clang-format -i on them):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "ok: $checked files as .clang-format lays them out"
