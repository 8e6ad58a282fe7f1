#!/usr/bin/env bash
# --help lists every subcommand; --version prints the build's version; bad usage exits 2.
set -euo pipefail
icedem=$1
work_err=$(mktemp)
trap 'rm -f "$work_err"' EXIT
help=$("$icedem" --help)
for word in serve run presets validate --version --port --db --workers --retain-days \
    --threads-per-job --cores --threads; do
  grep -q -- "$word" <<<"$help" || { echo "FAIL: --help does not mention $word"; exit 1; }
done
"$icedem" --version | grep -Eq '^icedem [0-9]+\.[0-9]+\.[0-9]+' || { echo "FAIL: --version"; exit 1; }
rc=0; "$icedem" frobnicate >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || { echo "FAIL: unknown command exit $rc"; exit 1; }
rc=0; "$icedem" serve --port notaport >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || { echo "FAIL: bad --port exit $rc"; exit 1; }
rc=0; "$icedem" serve --threads-per-job 0 >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || { echo "FAIL: --threads-per-job 0 exit $rc"; exit 1; }
rc=0; "$icedem" serve --cores 0 >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || { echo "FAIL: --cores 0 exit $rc"; exit 1; }
for days in 0 -1 abc 1x 1e9; do
  rc=0; "$icedem" serve --retain-days "$days" >/dev/null 2>"$work_err" || rc=$?
  [ "$rc" = 2 ] || { echo "FAIL: --retain-days $days exit $rc"; exit 1; }
  grep -q -- "--retain-days must be a number of days" "$work_err" ||
    { echo "FAIL: --retain-days $days message"; cat "$work_err"; exit 1; }
done
echo "help_version_test: passed"
