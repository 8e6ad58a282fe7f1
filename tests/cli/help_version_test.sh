#!/usr/bin/env bash
# --help lists every subcommand; --version prints the build's version; bad usage exits 2.
set -euo pipefail
icedem=$1
help=$("$icedem" --help)
for word in serve run presets --version --port --db --workers; do
  grep -q -- "$word" <<<"$help" || { echo "FAIL: --help does not mention $word"; exit 1; }
done
"$icedem" --version | grep -Eq '^icedem [0-9]+\.[0-9]+\.[0-9]+' || { echo "FAIL: --version"; exit 1; }
rc=0; "$icedem" frobnicate >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || { echo "FAIL: unknown command exit $rc"; exit 1; }
rc=0; "$icedem" serve --port notaport >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || { echo "FAIL: bad --port exit $rc"; exit 1; }
echo "help_version_test: passed"
