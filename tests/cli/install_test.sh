#!/usr/bin/env bash
# `cmake --install` puts a working icedem, its documentation and the systemd unit
# under a prefix; the unit passes `systemd-analyze verify` where systemd is present.
set -euo pipefail
build_dir=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build_dir" --prefix "$work/prefix" >"$work/install.log"
for f in bin/icedem share/doc/icedem/api.md share/doc/icedem/README.md share/icedem/icedem.service \
         lib/systemd/system/icedem.service share/doc/icedem/integration.md; do
  [ -f "$work/prefix/$f" ] || { echo "FAIL: $f not installed"; cat "$work/install.log"; exit 1; }
done
"$work/prefix/bin/icedem" --version | grep -q '^icedem [0-9]' || { echo "FAIL: installed icedem --version"; exit 1; }
"$work/prefix/bin/icedem" presets | grep -q kulluk || { echo "FAIL: installed icedem presets"; exit 1; }

unit="$work/prefix/share/icedem/icedem.service"
# The install writes the unit with its own prefix (deploy/systemd/icedem.service says
# /usr/local), in both places.
grep -q "^ExecStart=$work/prefix/bin/icedem serve " "$unit" || { echo "FAIL: unit's ExecStart"; exit 1; }
cmp -s "$unit" "$work/prefix/lib/systemd/system/icedem.service" || { echo "FAIL: two units differ"; exit 1; }
if command -v systemd-analyze >/dev/null; then
  # Verified against the binary just installed (verify checks that ExecStart exists).
  cp "$unit" "$work/icedem.service"
  systemd-analyze verify "$work/icedem.service" 2>"$work/verify.log" ||
    { echo "FAIL: systemd-analyze verify"; cat "$work/verify.log"; exit 1; }
  if [ -s "$work/verify.log" ]; then echo "FAIL: systemd-analyze warnings:"; cat "$work/verify.log"; exit 1; fi
  echo "unit verified with systemd-analyze"
fi
echo "install_test: passed"
