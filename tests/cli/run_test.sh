#!/usr/bin/env bash
# `icedem run` writes summary.json, series.csv, scenario.json and frames; bad input
# exits non-zero with the problem+json text the API gives; `icedem presets` lists and prints.
set -euo pipefail
icedem=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cat >"$work/job.json" <<'JSON'
{"type": "moored", "duration_s": 60,
 "ice": {"field_length_m": 300, "field_width_m": 300, "concentration": 0.5},
 "output": {"interval_s": 1.0, "frames": 2}}
JSON
"$icedem" run "$work/job.json" --out "$work/out" 2>"$work/progress" >/dev/null || fail "run exited $?"
for f in summary.json series.csv scenario.json frames/frame_000.svg frames/frame_001.svg; do
  [ -s "$work/out/$f" ] || fail "missing $f"
done
head -1 "$work/out/series.csv" | grep -q '^t_s,ice_fx_n,ice_fy_n,ice_mz_nm,ice_global_n,mooring_fx_n,mooring_fy_n,mooring_mz_nm,mooring_global_n,offset_x_m,offset_y_m,yaw_rad$' \
  || fail "series header: $(head -1 "$work/out/series.csv")"
rows=$(($(wc -l <"$work/out/series.csv") - 1))
[ "$rows" -ge 59 ] && [ "$rows" -le 61 ] || fail "expected ~60 rows at 1 s, got $rows"
python3 - "$work/out" <<'PY'
import json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
for k in ("ice_load", "mooring_load", "offset", "mooring", "ice_field", "numerics"):
    assert k in s, k
assert "impact" not in s and "tow_load" not in s
r = json.load(open(d + "/scenario.json"))
assert r["floater"]["mass_kg"] == 2.8e7 and r["ice"]["field_length_m"] == 300, r
PY
grep -q 'progress 100%' "$work/progress" || fail "no progress lines on stderr"

# --threads changes no bit of the result: the same run on two threads has the same
# summary (wall-clock figures aside) and series; a bad count is refused.
"$icedem" run "$work/job.json" --threads 2 --out "$work/out2" 2>/dev/null >/dev/null || fail "--threads 2 exited $?"
cmp -s "$work/out/series.csv" "$work/out2/series.csv" || fail "--threads 2 changed the series"
python3 - "$work/out" "$work/out2" <<'PY'
import json, sys
a, b = (json.load(open(d + "/summary.json")) for d in sys.argv[1:])
for s in (a, b):
    del s["numerics"]["wall_time_s"], s["numerics"]["floe_steps_per_s"]
assert a == b, "--threads 2 changed the summary"
PY
for n in 0 -1 x 257; do
  rc=0; "$icedem" run "$work/job.json" --threads "$n" --out "$work/bad_threads" 2>"$work/err" >/dev/null || rc=$?
  [ "$rc" = 2 ] || fail "--threads $n exit $rc"
  grep -q -- "--threads must be a whole number" "$work/err" || fail "--threads $n message: $(cat "$work/err")"
done

# Bad input: non-zero exit, problem+json on stderr listing the field.
echo '{"type": "moored", "ice": {"concentration": 2}, "bogus": 1}' >"$work/bad.json"
rc=0; "$icedem" run "$work/bad.json" --out "$work/bad" 2>"$work/err" >/dev/null || rc=$?
[ "$rc" -ne 0 ] || fail "invalid scenario accepted"
grep -q '"/ice/concentration"' "$work/err" || fail "no /ice/concentration error: $(cat "$work/err")"
grep -q '"/bogus"' "$work/err" || fail "no /bogus error"
grep -q '"status": 422' "$work/err" || fail "no problem status"

"$icedem" presets | grep -q '^kulluk' || fail "presets list"
"$icedem" presets hsva | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["type"]=="towed" and d["tow"]["line_stiffness_n_m"]==4.78e6'
# What the README tells a newcomer to start from: every preset, printed, is a job file
# `icedem run` accepts as it is (validated in full; --estimate runs nothing).
for preset in kulluk hsva timco; do
  "$icedem" presets "$preset" >"$work/preset.json"
  "$icedem" run "$work/preset.json" --estimate >"$work/estimate.json" 2>"$work/err" \
    || fail "presets $preset is not a job icedem run accepts: $(cat "$work/err")"
  python3 -c 'import json,sys; assert json.load(open(sys.argv[1]))["steps"] > 0' "$work/estimate.json" \
    || fail "presets $preset: no estimate"
done
rc=0; "$icedem" presets nope >/dev/null 2>&1 || rc=$?
[ "$rc" -ne 0 ] || fail "unknown preset accepted"
echo "run_test: passed"
