#!/usr/bin/env bash
# `icedem validate --quick` runs the reference cases, writes report.md, report.json and
# the SVG plots, and its numbers meet the checks of docs/model.md §6. The paper targets
# (impact fit at 1, 10, 100 MPa and its growth per decade of E) are asserted as what they
# are: each recomputed here from the run's own numbers and the published values, its met
# flag and remaining factor consistent with them, and the exit code 0 iff every check passed.
set -euo pipefail
icedem=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

rc=0
"$icedem" validate --quick --out "$work/report" >"$work/out" 2>"$work/err" || rc=$?
[ -s "$work/report/report.json" ] || { cat "$work/err"; fail "validate --quick exited $rc without report.json"; }
for f in report.md report.json impact.svg towed_force.svg free_decay.svg static_offset.svg \
         sweep.svg series_c20.svg series_c90.svg offset.svg snapshot_c20.svg snapshot_c90.svg \
         peaks.svg; do
  [ -s "$work/report/$f" ] || fail "missing $f"
done
for f in "$work"/report/*.svg; do
  head -c 200 "$f" | grep -q '<svg' || fail "$f is not an SVG"
  tail -c 10 "$f" | grep -q '</svg>' || fail "$f is truncated"
done
# Every image the report links exists.
grep -o '](\([a-z0-9_]*\.svg\))' "$work/report/report.md" | tr -d '()]' | while read -r img; do
  [ -s "$work/report/$img" ] || fail "report.md links missing $img"
done
# 3 impacts + 3 towed + free decay + 3 sweep + 2 x 3 peaks.
grep -q 'validate: \[16/16\]' "$work/err" || fail "no progress lines on stderr"

python3 - "$work/report/report.json" "$work/report/report.md" "$work/out" "$rc" <<'PY'
import json, math, statistics, sys
r = json.load(open(sys.argv[1]))
md = open(sys.argv[2]).read()
out = open(sys.argv[3]).read()
rc = int(sys.argv[4])
close = lambda a, b: math.isclose(a, b, rel_tol=1e-12)
assert r["mode"] == "quick"

# Exit code: 0 iff every check passed; targets do not enter it.
checks = r["checks"]
all_passed = all(c["passed"] for c in checks)
assert r["passed"] is all_passed, checks
assert (rc == 0) == all_passed, (rc, checks)
assert rc in (0, 1), rc

# Impact fit at the three moduli of docs/model.md §6.1 (the paper's Fig. 6).
paper = {1e6: 75.8, 1e7: 165.7, 1e8: 357.3}
im = r["impact"]
moduli = im["moduli"]
assert [m["elastic_modulus_pa"] for m in moduli] == list(paper), moduli
a = []
for m in moduli:
    p = paper[m["elastic_modulus_pa"]]
    assert m["count"] == 530 and m["coefficient"] > 0, m["count"]
    assert len(m["impacts"]) == 530
    assert m["paper"] == p
    assert close(m["band"][0], 0.75 * p) and close(m["band"][1], 1.25 * p), m["band"]
    assert m["met"] == (0.75 * p <= m["coefficient"] <= 1.25 * p), m
    assert close(m["factor"], p / m["coefficient"]), m["factor"]
    a.append(m["coefficient"])
growth = im["growth"]
assert len(growth) == 2
for i, g in enumerate(growth):
    assert close(g["growth"], a[i + 1] / a[i]), (g, a)
    assert g["band"] == [1.8, 2.6]
    assert g["met"] == (1.8 <= g["growth"] <= 2.6), g
    assert close(g["factor"], 2.2 / g["growth"]), g
# The trend check: a stiffer contact cannot lower the peaks of the same impacts.
rise = [c for c in checks if c["name"].startswith("impact: a grows with E")]
assert len(rise) == 1 and rise[0]["passed"] == (a[0] < a[1] < a[2]), (rise, a)
assert rise[0]["passed"], a

# Targets: in --quick the five impact ones (the peaks' band does not apply on the small
# field); each met flag and factor recomputed from its value and band.
targets = r["targets"]
assert len(targets) == 5, [t["name"] for t in targets]
assert [t["value"] for t in targets] == a + [g["growth"] for g in growth]
for t in targets:
    lo, hi = t["band"]
    assert t["met"] == (lo <= t["value"] <= hi), t
    f = 0.5 * (lo + hi) / t["value"]
    assert close(t["factor"], f), t
    # A missed target is named in the report with the factor still to go.
    if not t["met"]:
        verdict = "x%.2f %s the paper" % (max(f, 1 / f), "below" if f > 1 else "above")
        assert any(t["name"] in line and "missed" in line and verdict in line
                   for line in md.splitlines()), (t["name"], verdict)
missed = sum(not t["met"] for t in targets)
assert r["targets_missed"] == missed
assert ("%d of %d paper targets missed" % (missed, len(targets))) in md
if rc == 0:
    assert ("%d of %d paper targets missed" % (missed, len(targets))) in out, out

# Peaks at 20% and 90% over >= 3 seeds on the quick field.
pk = r["peaks"]
assert pk["paper_band_applies"] is False
cases = pk["cases"]
assert [c["concentration"] for c in cases] == [0.2, 0.9], cases
bands = {0.2: [0.5e6, 0.7e6], 0.9: [1.5e6, 2.0e6]}
for c in cases:
    assert len(c["seeds"]) >= 3 and len(set(c["seeds"])) == len(c["seeds"]), c["seeds"]
    assert len(c["maxima_n"]) == len(c["seeds"]) and all(m > 0 for m in c["maxima_n"]), c
    assert close(c["median_n"], statistics.median(c["maxima_n"])), c
    assert c["min_n"] == min(c["maxima_n"]) and c["max_n"] == max(c["maxima_n"]), c
    assert c["paper_band_n"] == bands[c["concentration"]], c
    assert close(c["factor"], sum(c["paper_band_n"]) / 2 / c["median_n"]), c
    assert "met" not in c, c
    # The seeds give different fields, hence different maxima.
    assert len(set(c["maxima_n"])) > 1, c["maxima_n"]
peak_check = [c for c in checks if c["name"].startswith("peaks: median max ice load at 90%")]
assert len(peak_check) == 1, checks
assert peak_check[0]["passed"] == (cases[1]["median_n"] > cases[0]["median_n"]), peak_check
assert pk["median_rises"] == peak_check[0]["passed"]

# The correctness checks of the other cases.
d = r["free_decay"]
assert abs(d["period_s"] / d["expected_period_s"] - 1) <= 0.01, d
assert abs(d["damping_ratio"] / 0.04 - 1) <= 0.10, d
sweep = r["sweep"]["cases"]
assert [c["concentration"] for c in sweep] == [0.2, 0.5, 0.9], sweep
assert sweep[-1]["ice_load_max_n"] > sweep[0]["ice_load_max_n"], sweep
tow = r["towed"]["cases"]
assert all(tow[i]["tow_force_mean_n"] < tow[i + 1]["tow_force_mean_n"] for i in range(2)), tow
# Every correctness check passes on the quick run (they are not paper levels).
assert all_passed, [c for c in checks if not c["passed"]]
PY
# Bad arguments are a usage error.
rc=0; "$icedem" validate --bogus >/dev/null 2>&1 || rc=$?
[ "$rc" -eq 2 ] || fail "validate --bogus exited $rc, expected 2"
echo "validate_test: passed"
