#!/usr/bin/env bash
# The Debian package (CPack) as a user gets it: one icedem_<version>_<arch>.deb whose
# control fields name it and its runtime libraries, holding /usr/bin/icedem, the
# systemd unit (ExecStart on /usr/bin/icedem, DynamicUser) and the docs; unpacked with
# `dpkg -x` into a temporary root, its binary runs the timco preset and gives the
# summary the build tree's binary gives.
#   usage: package_test.sh DIR_WITH_THE_DEB PATH/TO/build/icedem
set -euo pipefail
dir=$1
built=$(readlink -f "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

version=$("$built" --version | sed -n 's/^icedem \([0-9.]*\).*/\1/p')
debs=("$dir"/icedem_"$version"_*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || fail "not one icedem_${version}_*.deb in $dir: ${debs[*]}"
deb=${debs[0]}
[ "$(dpkg-deb -f "$deb" Package)" = icedem ] || fail "Package is not icedem"
[ "$(dpkg-deb -f "$deb" Version)" = "$version" ] || fail "Version $(dpkg-deb -f "$deb" Version), not $version"
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libsqlite3-0 libssl3 libpq5 libstdc++6; do
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib: $depends"
done

root="$work/root"
dpkg -x "$deb" "$root"
for f in usr/bin/icedem usr/lib/systemd/system/icedem.service usr/share/icedem/icedem.service \
         usr/share/doc/icedem/README.md usr/share/doc/icedem/api.md \
         usr/share/doc/icedem/integration.md usr/share/doc/icedem/deploy.md; do
  [ -f "$root/$f" ] || fail "$f not in the package ($(dpkg-deb -c "$deb" | awk '{print $6}' | tr '\n' ' '))"
done
unit="$root/usr/lib/systemd/system/icedem.service"
grep -q '^ExecStart=/usr/bin/icedem serve ' "$unit" || fail "the unit's ExecStart is not /usr/bin/icedem"
grep -q '^DynamicUser=yes' "$unit" || fail "the unit does not run as a dynamic (non-root) user"
if grep -q '/usr/local/' "$unit"; then fail "the packaged unit names /usr/local"; fi
if command -v systemd-analyze >/dev/null; then
  sed "s|/usr/bin/icedem|$root/usr/bin/icedem|" "$unit" >"$work/icedem.service"
  systemd-analyze verify "$work/icedem.service" 2>"$work/verify.log" ||
    { cat "$work/verify.log"; fail "systemd-analyze verify"; }
  if [ -s "$work/verify.log" ]; then cat "$work/verify.log"; fail "systemd-analyze warnings"; fi
fi

installed="$root/usr/bin/icedem"
[ "$("$installed" --version)" = "$("$built" --version)" ] || fail "installed --version differs"
"$installed" presets timco >"$work/job.json"
(cd "$work" && "$installed" run job.json --out installed >/dev/null 2>&1) || fail "installed icedem run"
(cd "$work" && "$built" run job.json --out built >/dev/null 2>&1) || fail "build tree's icedem run"
strip_clock() {
  python3 -c 'import json, sys; s = json.load(open(sys.argv[1]))
for k in ("wall_time_s", "floe_steps_per_s"): s["numerics"].pop(k)
print(json.dumps(s, sort_keys=True))' "$1"
}
[ "$(strip_clock "$work/installed/summary.json")" = "$(strip_clock "$work/built/summary.json")" ] ||
  fail "the installed binary's summary differs from the build tree's"
cmp -s "$work/installed/series.csv" "$work/built/series.csv" || fail "series differ"
echo "package_test: $(basename "$deb") passed (Depends: $depends)"
