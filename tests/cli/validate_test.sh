#!/usr/bin/env bash
# `icedem validate --quick` runs the reference cases, writes report.md, report.json and
# the SVG plots, and its numbers meet the checks of docs/model.md §6. The paper targets
# (impact fit at 1, 10, 100 MPa and its growth per decade of E) are asserted as what they
# are: each recomputed here from the run's own numbers and the published values, its met
# flag and remaining factor consistent with them, and the exit code 0 iff every check passed.
# Every reference number, band and tolerance is read from `icedem validate
# --list-references` (validation/references.json, the one table), never repeated here; the
# thresholds docs/model.md §6 states are checked against it.
set -euo pipefail
icedem=$1
docs=$(cd "$(dirname "$0")/../../docs" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$icedem" validate --list-references >"$work/references.json" ||
  fail "validate --list-references failed"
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
# The impacts, the towed cases, the free decay, the quick sweep and the peaks over seeds.
runs=$(python3 -c 'import json, sys; r = json.load(open(sys.argv[1]))
print(len(r["impact"]["moduli"]) + len(r["towed"]["cases"]) + 1 +
      len(r["case_study"]["quick_sweep_concentrations"]) +
      len(r["peaks"]["cases"]) * len(r["peaks"]["seeds"]))' "$work/references.json")
grep -q "validate: \[$runs/$runs\]" "$work/err" || fail "no progress lines [$runs/$runs] on stderr"

python3 - "$work/report/report.json" "$work/report/report.md" "$work/out" "$rc" \
  "$work/references.json" "$docs/model.md" <<'PY'
import json, math, statistics, sys
r = json.load(open(sys.argv[1]))
md = open(sys.argv[2]).read()
out = open(sys.argv[3]).read()
rc = int(sys.argv[4])
ref = json.load(open(sys.argv[5]))
model = " ".join(open(sys.argv[6]).read().split())  # the prose, lines joined
close = lambda a, b: math.isclose(a, b, rel_tol=1e-12)
assert r["mode"] == "quick"
# The report carries the table it was made with.
assert r["references"] == ref, "report.json references differ from --list-references"
g = lambda v: "%g" % v

# docs/model.md §6 states the thresholds in prose: they must be the table's.
tol = ref["impact"]["tolerance"]
glo, ghi = ref["impact"]["growth_band"]
seeds = ref["peaks"]["seeds"]
paper_a = [m["paper_coefficient"] for m in ref["impact"]["moduli"]]
for phrase in ["within %s%% of the paper's a" % g(100 * tol),
               "growth per decade of E in [%s, %s]" % (g(glo), g(ghi)),
               "median over seeds %d-%d" % (seeds[0], seeds[-1]),
               "a = %s at E = 1 MPa, %s at 10 MPa and %s at 100 MPa" % tuple(g(a) for a in paper_a),
               "zeta_moor = %s" % g(ref["free_decay"]["paper_damping_ratio"]),
               "K_x = K_y = %s N/m" % ("%.2e" % ref["free_decay"]["published_kx_n_m"])
                   .replace("e+0", "e")]:
    assert phrase in model, "docs/model.md does not say: " + phrase

# Exit code: 0 iff every check passed; targets do not enter it.
checks = r["checks"]
all_passed = all(c["passed"] for c in checks)
assert r["passed"] is all_passed, checks
assert (rc == 0) == all_passed, (rc, checks)
assert rc in (0, 1), rc

# Impact fit at the moduli of docs/model.md §6.1 (the paper's Fig. 6).
paper = {m["elastic_modulus_pa"]: m["paper_coefficient"] for m in ref["impact"]["moduli"]}
im = r["impact"]
assert im["tolerance"] == tol
moduli = im["moduli"]
assert [m["elastic_modulus_pa"] for m in moduli] == list(paper), moduli
a = []
for m in moduli:
    p = paper[m["elastic_modulus_pa"]]
    assert m["count"] == 530 and m["coefficient"] > 0, m["count"]
    assert len(m["impacts"]) == 530
    assert m["paper"] == p
    assert close(m["band"][0], (1 - tol) * p) and close(m["band"][1], (1 + tol) * p), m["band"]
    assert m["met"] == ((1 - tol) * p <= m["coefficient"] <= (1 + tol) * p), m
    assert close(m["factor"], p / m["coefficient"]), m["factor"]
    a.append(m["coefficient"])
growth = im["growth"]
assert len(growth) == len(paper) - 1
for i, gr in enumerate(growth):
    assert close(gr["growth"], a[i + 1] / a[i]), (gr, a)
    assert gr["band"] == [glo, ghi]
    assert gr["met"] == (glo <= gr["growth"] <= ghi), gr
    assert close(gr["factor"], (glo + ghi) / 2 / gr["growth"]), gr
# The trend check: a stiffer contact cannot lower the peaks of the same impacts.
rise = [c for c in checks if c["name"].startswith("impact: a grows with E")]
assert len(rise) == 1 and rise[0]["passed"] == (a[0] < a[1] < a[2]), (rise, a)
assert rise[0]["passed"], a

# Targets: in --quick the five impact ones (the peaks' band does not apply on the small
# field); each met flag and factor recomputed from its value and band.
targets = r["targets"]
assert len(targets) == 2 * len(paper) - 1, [t["name"] for t in targets]
assert [t["value"] for t in targets] == a + [gr["growth"] for gr in growth]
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
assert pk["seeds"] == seeds
cases = pk["cases"]
bands = {c["concentration"]: c["paper_band_n"] for c in ref["peaks"]["cases"]}
assert [c["concentration"] for c in cases] == list(bands), cases
for c in cases:
    assert c["seeds"] == seeds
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
assert peak_check[0]["passed"] == (cases[-1]["median_n"] > cases[0]["median_n"]), peak_check
assert pk["median_rises"] == peak_check[0]["passed"]

# The correctness checks of the other cases.
d = r["free_decay"]
fd = ref["free_decay"]
assert d["paper_damping_ratio"] == fd["paper_damping_ratio"], d
assert abs(d["period_s"] / d["expected_period_s"] - 1) <= fd["period_tolerance"], d
assert abs(d["damping_ratio"] / fd["paper_damping_ratio"] - 1) <= fd["damping_tolerance"], d
assert r["static_offset"]["published_kx_n_m"] == fd["published_kx_n_m"]
assert len(r["static_offset"]["offset_m"]) == ref["static_offset"]["points"]
sweep = r["sweep"]["cases"]
assert [c["concentration"] for c in sweep] == ref["case_study"]["quick_sweep_concentrations"], sweep
assert sweep[-1]["ice_load_max_n"] > sweep[0]["ice_load_max_n"], sweep
tow = r["towed"]["cases"]
assert [c["concentration"] for c in tow] == [c["concentration"] for c in ref["towed"]["cases"]]
assert all(tow[i]["tow_force_mean_n"] < tow[i + 1]["tow_force_mean_n"] for i in range(2)), tow
# Every correctness check passes on the quick run (they are not paper levels).
assert all_passed, [c for c in checks if not c["passed"]]
PY
# Bad arguments are a usage error.
rc=0; "$icedem" validate --bogus >/dev/null 2>&1 || rc=$?
[ "$rc" -eq 2 ] || fail "validate --bogus exited $rc, expected 2"
echo "validate_test: passed"
